// evalctl: force-included (-include) into vikit_common's and SVO's C++ files when the image
// builds them against Debian 12 (OpenCV 4.6, Boost 1.74); see dockerfiles/svo/Dockerfile.
// OpenCV 4 keeps the C constants SVO 1.0 and vikit use (CV_RANSAC, CV_WINDOW_AUTOSIZE,
// CV_INTER_LINEAR, CV_GRAY2RGB) only in its legacy C headers: include them once here instead
// of renaming the constants file by file. Boost 1.74 no longer puts bind's placeholders
// (_1, _2, ...) into the global namespace unless <boost/bind.hpp> is what got included; SVO's
// frame_handler_mono.cpp uses them unqualified.
#ifndef EVALCTL_SVO_COMPAT_H
#define EVALCTL_SVO_COMPAT_H
#include <opencv2/opencv.hpp>
#include <opencv2/core/core_c.h>
#include <opencv2/imgproc/imgproc_c.h>
#include <opencv2/calib3d/calib3d_c.h>
#include <opencv2/highgui/highgui_c.h>
#include <boost/bind/bind.hpp>
using namespace boost::placeholders;
#endif
