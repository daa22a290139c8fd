// evalctl: force-included (-include) into every C++ file of ORB-SLAM2 and its DBoW2 when the
// image builds them against Debian 12's OpenCV 4.6 (dockerfiles/orb_slam2/Dockerfile).
// ORB-SLAM2 was written for OpenCV 2/3, whose <opencv/cv.h> pulled in the C API and its
// constants (CV_LOAD_IMAGE_UNCHANGED, CV_BGR2GRAY, CV_FONT_HERSHEY_PLAIN, CV_AA, ...). OpenCV 4
// removed <opencv/cv.h> (see opencv/cv.h beside this file) but still ships the legacy headers
// that define those names: including them here fixes every file at once instead of renaming
// constants file by file. <unistd.h>: usleep, which glibc no longer declares through the C++
// standard headers gcc 12 uses.
#ifndef EVALCTL_COMPAT_H
#define EVALCTL_COMPAT_H
#include <unistd.h>
#include <opencv2/opencv.hpp>
#include <opencv2/core/core_c.h>
#include <opencv2/imgproc/imgproc_c.h>
#include <opencv2/imgcodecs/legacy/constants_c.h>
#endif
