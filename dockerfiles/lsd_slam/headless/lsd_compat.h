// evalctl: force-included (-include) into every C++ file of LSD-SLAM (lsd_slam_noros) when the
// image builds it against Debian 12 (OpenCV 4.6, Boost 1.74); see dockerfiles/lsd_slam/Dockerfile.
// LSD-SLAM was written for OpenCV 2: CV_GRAY2RGB, CV_LOAD_IMAGE_GRAYSCALE, cvPoint, CV_FONT_*,
// CV_RGB, cvWaitKey live on in OpenCV 4 only in its legacy C headers, included once here instead
// of renaming each use. Boost 1.74 keeps bind's placeholders (_1 _2 _3, used unqualified in
// util/index_thread_reduce.h) out of the global namespace unless <boost/bind.hpp> is included.
#ifndef EVALCTL_LSD_COMPAT_H
#define EVALCTL_LSD_COMPAT_H
#include <opencv2/opencv.hpp>
#include <opencv2/core/core_c.h>
#include <opencv2/imgproc/imgproc_c.h>
#include <opencv2/imgcodecs/legacy/constants_c.h>
#include <opencv2/highgui/highgui_c.h>
#include <boost/bind/bind.hpp>
using namespace boost::placeholders;
#endif
