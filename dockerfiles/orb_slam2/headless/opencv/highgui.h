// evalctl: OpenCV 4 has no <opencv/highgui.h>; see opencv/cv.h.
#include "../evalctl_compat.h"
