// evalctl: OpenCV 4 has no <opencv/cv.h>; the OpenCV 2/3 header it stood for is the C++ API
// plus the legacy C constants, which evalctl_compat.h provides (force-included anyway).
#include "../evalctl_compat.h"
