// lsd_run: evalctl's headless driver of LSD-SLAM (lsd_slam_noros). Written for evalctl
// (dockerfiles/lsd_slam): the image builds it in place of upstream's main_on_images, whose
// target already has LSD-SLAM's include paths and libraries. Upstream's main uses fake
// timestamps, opens a display and writes no trajectory; this one:
//
//   lsd_run <sequence_dir> <calibration.yaml> <output_dir>
//           [--kf_usage=X] [--kf_dist=X] [--min_use_grad=X]
//
// - reads the canonical sequence: rgb.txt ("timestamp relative/path", '#' comments) and the flat
//   calibration.yaml (width height fx fy cx cy k1 k2 p1 p2 k3);
// - undistorts every frame with OpenCV to a pinhole image whose size is the input's rounded down
//   to multiples of 16 (LSD-SLAM's requirement; 640x480 for TUM), the new camera matrix from
//   cv::getOptimalNewCameraMatrix (alpha 0: only valid pixels), which is the K LSD-SLAM gets;
// - randomInit on frame 0, then trackFrame(image, i, blockUntilMapped = true, t_i) for every
//   other frame: blocking, so a run is reproducible and independent of the machine's speed;
//   frames are fed as fast as LSD-SLAM takes them (unpaced);
// - times each of those calls (steady clock around the call that hands LSD-SLAM the frame, so
//   with blockUntilMapped the mapping of that frame too; reading and undistorting the image
//   excluded): output_dir/frame_times.txt, one line "stamp seconds" per frame fed, flushed per
//   line, so a run stopped by the signal ladder keeps the frames it processed;
// - finalize() (final constraint search and optimisation), then getAllPoses(): every frame's
//   camera-to-world pose, sorted by frame id, as TUM lines with the frame's real timestamp in
//   output_dir/trajectory.txt (rotation from rotationMatrix(), translation as is: the Sim(3)
//   scale of the map is dropped, evalctl aligns monocular trajectories with Sim(3) anyway), and
//   the keyframes (isInGraph) likewise in output_dir/keyframes.txt.
// SIGINT/SIGTERM stop feeding frames; what was tracked is still finalised and written.
// Exit 0 ok, 2 bad input.

#if __has_include("slam_system.h")
#include "slam_system.h"
#elif __has_include("SlamSystem.h")
#include "SlamSystem.h"
#else
#error "evalctl lsd_run: LSD-SLAM's SlamSystem header not found"
#endif
#if __has_include("model/frame_pose_struct.h")
#include "model/frame_pose_struct.h"
#elif __has_include("model/FramePoseStruct.h")
#include "model/FramePoseStruct.h"
#elif __has_include("DataStructures/FramePoseStruct.h")
#include "DataStructures/FramePoseStruct.h"
#elif __has_include("model/frame.h")
#include "model/frame.h"
#else
#error "evalctl lsd_run: LSD-SLAM's FramePoseStruct header not found"
#endif
#include "util/settings.h"

#include <opencv2/opencv.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int fail(const std::string& msg) {
  std::cerr << "lsd_run: " << msg << std::endl;
  return 2;
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  size_t a = s.find_first_not_of(ws);
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(ws) - a + 1);
}

bool read_calibration(const std::string& path, std::map<std::string, double>& out, std::string& err) {
  std::ifstream f(path.c_str());
  if (!f) {
    err = "cannot read " + path;
    return false;
  }
  std::string line;
  while (std::getline(f, line)) {
    std::string s = trim(line.substr(0, line.find('#')));
    size_t colon = s.find(':');
    if (s.empty() || colon == std::string::npos) continue;
    std::string key = trim(s.substr(0, colon)), val = trim(s.substr(colon + 1));
    char* end = nullptr;
    double v = std::strtod(val.c_str(), &end);
    if (!val.empty() && end && *end == '\0') out[key] = v;
  }
  const char* need[] = {"width", "height", "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
  for (const char* k : need) {
    if (!out.count(k)) {
      err = path + ": missing or non-numeric " + k;
      return false;
    }
  }
  return true;
}

// SlamSystem's constructor: (w, h, K, enableSLAM = true) in lsd_slam_noros as in tum-vision's
// lsd_slam_core; its later refactor takes an output wrapper instead (none here: nothing is
// published).
template <class S>
auto make_system(int w, int h, const Eigen::Matrix3f& K, int) -> decltype(new S(w, h, K, true)) {
  return new S(w, h, K, true);
}
template <class S>
S* make_system(int w, int h, const Eigen::Matrix3f& K, long) {
  return new S(w, h, K, std::shared_ptr<lsd_slam::Output3DWrapper>());
}

template <class Pose>
void write_tum(std::ostream& o, double t, Pose* p) {
  const auto camToWorld = p->getCamToWorld();
  const Eigen::Matrix3d R = camToWorld.rotationMatrix().template cast<double>();
  const Eigen::Vector3d x = camToWorld.translation().template cast<double>();
  const Eigen::Quaterniond q(R);
  o << std::fixed << std::setprecision(9) << t << " " << x[0] << " " << x[1] << " " << x[2] << " " << q.x() << " " << q.y()
    << " " << q.z() << " " << q.w() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4)
    return fail("usage: lsd_run <sequence_dir> <calibration.yaml> <output_dir> [--kf_usage=X] [--kf_dist=X] "
                "[--min_use_grad=X]");
  const std::string seq = argv[1], calib = argv[2], out = argv[3];
  for (int i = 4; i < argc; ++i) {
    std::string a(argv[i]);
    size_t eq = a.find('=');
    std::string key = a.substr(0, eq);
    float v = eq == std::string::npos ? 0.f : std::strtof(a.c_str() + eq + 1, nullptr);
    if (key == "--kf_usage")
      lsd_slam::KFUsageWeight = v;
    else if (key == "--kf_dist")
      lsd_slam::KFDistWeight = v;
    else if (key == "--min_use_grad")
      lsd_slam::minUseGrad = v;
    else
      return fail("unknown option " + a);
  }
  lsd_slam::displayDepthMap = false;  // headless (also the image's default: settings.cc)

  std::map<std::string, double> c;
  std::string err;
  if (!read_calibration(calib, c, err)) return fail(err);
  std::ifstream list((seq + "/rgb.txt").c_str());
  if (!list) return fail("cannot read " + seq + "/rgb.txt");
  std::vector<std::pair<double, std::string> > frames;
  std::string line;
  for (int n = 1; std::getline(list, line); ++n) {
    std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    std::istringstream ss(s);
    double t;
    std::string rel;
    if (!(ss >> t >> rel)) return fail(seq + "/rgb.txt:" + std::to_string(n) + ": expected 'timestamp path'");
    frames.push_back(std::make_pair(t, rel));
  }
  if (frames.empty()) return fail(seq + "/rgb.txt lists no frames");

  // Undistortion to a pinhole image of a size LSD-SLAM accepts.
  const cv::Size in_size(static_cast<int>(c["width"]), static_cast<int>(c["height"]));
  const cv::Size out_size(in_size.width / 16 * 16, in_size.height / 16 * 16);
  if (out_size.width < 16 || out_size.height < 16) return fail("image too small for LSD-SLAM");
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c["fx"], 0, c["cx"], 0, c["fy"], c["cy"], 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << c["k1"], c["k2"], c["p1"], c["p2"], c["k3"]);
  const cv::Mat newK = cv::getOptimalNewCameraMatrix(K, D, in_size, 0.0, out_size);
  cv::Mat map1, map2;
  cv::initUndistortRectifyMap(K, D, cv::Mat(), newK, out_size, CV_16SC2, map1, map2);
  Eigen::Matrix3f Kf;
  Kf << float(newK.at<double>(0, 0)), 0.f, float(newK.at<double>(0, 2)), 0.f, float(newK.at<double>(1, 1)),
      float(newK.at<double>(1, 2)), 0.f, 0.f, 1.f;
  std::cout << "lsd_run: " << frames.size() << " frames, " << in_size.width << "x" << in_size.height << " -> "
            << out_size.width << "x" << out_size.height << ", fx " << Kf(0, 0) << " fy " << Kf(1, 1) << " cx "
            << Kf(0, 2) << " cy " << Kf(1, 2) << std::endl;

  lsd_slam::SlamSystem* system = make_system<lsd_slam::SlamSystem>(out_size.width, out_size.height, Kf, 0);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::ofstream times((out + "/frame_times.txt").c_str());
  if (!times) return fail("cannot write into " + out);
  times << std::fixed;
  cv::Mat undist(out_size, CV_8UC1);
  size_t fed = 0;
  for (size_t i = 0; i < frames.size() && !g_stop; ++i) {
    const std::string path = seq + "/" + frames[i].second;
    cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) return fail("cannot read image " + path);
    if (img.size() != in_size) return fail(path + ": size differs from calibration.yaml");
    cv::remap(img, undist, map1, map2, cv::INTER_LINEAR);
    if (!undist.isContinuous()) undist = undist.clone();
    const auto t0 = std::chrono::steady_clock::now();
    if (i == 0)
      system->randomInit(undist.data, frames[i].first, 0);
    else
      system->trackFrame(undist.data, static_cast<unsigned int>(i), true, frames[i].first);
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    times << std::setprecision(9) << frames[i].first << " " << spent << std::endl;
    ++fed;
  }
  system->finalize();

  auto poses = system->getAllPoses();
  std::vector<std::pair<int, size_t> > order;  // (frame id, index into poses)
  for (size_t k = 0; k < poses.size(); ++k)
    if (poses[k] != nullptr && poses[k]->frameID >= 0 && size_t(poses[k]->frameID) < fed)
      order.push_back(std::make_pair(int(poses[k]->frameID), k));
  std::sort(order.begin(), order.end());
  std::ofstream traj((out + "/trajectory.txt").c_str()), kfs((out + "/keyframes.txt").c_str());
  if (!traj || !kfs) return fail("cannot write into " + out);
  size_t n_frames = 0, n_kfs = 0;
  int last = -1;
  for (const auto& o : order) {
    if (o.first == last) continue;  // one pose per frame
    last = o.first;
    auto* p = poses[o.second];
    write_tum(traj, frames[o.first].first, p);
    ++n_frames;
    if (p->isInGraph) {
      write_tum(kfs, frames[o.first].first, p);
      ++n_kfs;
    }
  }
  traj.close();
  kfs.close();
  std::cout << "lsd_run: " << n_frames << " of " << fed << " frames with a pose, " << n_kfs << " keyframes"
            << std::endl;
  delete system;
  return 0;
}
