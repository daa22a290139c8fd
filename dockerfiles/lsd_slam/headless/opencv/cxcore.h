// evalctl: OpenCV 4 has no <opencv/cxcore.h> (an OpenCV 2 header); lsd_compat.h provides what it did.
#include "../lsd_compat.h"
