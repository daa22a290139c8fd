// svo_run: evalctl's headless driver of SVO 1.0 (rpg_svo), the benchmark loop of svo_ros
// without ROS. Written for evalctl (dockerfiles/svo); built inside SVO's own CMake project, so
// it gets SVO's definitions (-DSVO_TRACE) and flags.
//
//   svo_run <sequence_dir> <calibration.yaml> <output_dir> [--max_n_kfs=N] [--grid_size=N]
//
// sequence_dir/rgb.txt   "timestamp relative/path.png" per frame (canonical layout, '#' comments)
// calibration.yaml       flat "key: value" (canonical schema 1): width height fx fy cx cy and
//                        k1 k2 p1 p2 k3 (OpenCV order) -> vk::PinholeCamera(d0..d4)
// output_dir/trajectory.txt  one TUM line "t tx ty tz qx qy qz qw" (camera-to-world,
//                        T_f_w_.inverse()) for every frame after which SVO is in
//                        STAGE_DEFAULT_FRAME (tracking), with the frame's own timestamp;
//                        flushed per line, so a run stopped by the signal ladder keeps it.
// output_dir/            SVO's trace files (Config::traceDir(), default /tmp upstream).
// SIGINT/SIGTERM end the loop between frames. Exit 0 ok, 2 bad input.
#include <svo/config.h>
#include <svo/frame.h>
#include <svo/frame_handler_mono.h>
#include <vikit/pinhole_camera.h>

#include <opencv2/opencv.hpp>

#include <Eigen/Geometry>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int fail(const std::string& msg) {
  std::cerr << "svo_run: " << msg << std::endl;
  return 2;
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  size_t a = s.find_first_not_of(ws);
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(ws) - a + 1);
}

// The canonical calibration.yaml: flat "key: value" lines of numbers (others are ignored).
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4)
    return fail("usage: svo_run <sequence_dir> <calibration.yaml> <output_dir> [--max_n_kfs=N] [--grid_size=N]");
  const std::string seq = argv[1], calib = argv[2], out = argv[3];
  for (int i = 4; i < argc; ++i) {
    std::string a(argv[i]);
    if (a.rfind("--max_n_kfs=", 0) == 0)
      svo::Config::maxNKfs() = std::strtoul(a.c_str() + 12, nullptr, 10);
    else if (a.rfind("--grid_size=", 0) == 0)
      svo::Config::gridSize() = std::strtoul(a.c_str() + 12, nullptr, 10);
    else
      return fail("unknown option " + a);
  }
  std::map<std::string, double> c;
  std::string err;
  if (!read_calibration(calib, c, err)) return fail(err);

  // Frames in rgb.txt order, with their timestamps.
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

  // SVO writes its trace files (-DSVO_TRACE) into traceDir, read when the frame handler is made.
  svo::Config::traceDir() = out;
  vk::PinholeCamera cam(c["width"], c["height"], c["fx"], c["fy"], c["cx"], c["cy"],
                        c["k1"], c["k2"], c["p1"], c["p2"], c["k3"]);
  svo::FrameHandlerMono vo(&cam);
  vo.start();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::ofstream traj((out + "/trajectory.txt").c_str());
  if (!traj) return fail("cannot write " + out + "/trajectory.txt");
  traj << std::fixed;
  size_t tracked = 0;
  for (size_t i = 0; i < frames.size() && !g_stop; ++i) {
    const std::string path = seq + "/" + frames[i].second;
    cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) return fail("cannot read image " + path);
    vo.addImage(img, frames[i].first);
    if (vo.stage() != svo::FrameHandlerMono::STAGE_DEFAULT_FRAME || vo.lastFrame() == NULL) continue;
    const Sophus::SE3 T_w_f = vo.lastFrame()->T_f_w_.inverse();
    const Eigen::Quaterniond q(T_w_f.rotation_matrix());
    const Eigen::Vector3d p = T_w_f.translation();
    traj << std::setprecision(9) << frames[i].first << " " << p[0] << " " << p[1]
         << " " << p[2] << " " << q.x() << " " << q.y() << " " << q.z() << " " << q.w() << std::endl;
    ++tracked;
  }
  std::cout << "svo_run: " << tracked << " of " << frames.size() << " frames tracked" << std::endl;
  return 0;
}
