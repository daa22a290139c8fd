// svo_run: SVO 1.0's test_pipeline benchmark loop with inputs, for evalctl.
//
//   svo_run CAMERA.txt IMAGES.txt TRACE.txt [--max_n_kfs=N] [--grid_size=N]
//
// CAMERA.txt: "width height fx fy cx cy k1 k2 p1 p2 k3" (vikit PinholeCamera).
// IMAGES.txt: "timestamp path" per line, in order.
// TRACE.txt:  after every frame "timestamp stage quality n_obs tx ty tz qx qy qz qw",
//             the pose being lastFrame()->T_f_w_.inverse() (camera-to-world).
// Flushed per line so a run stopped by the signal ladder keeps what it tracked;
// SIGINT/SIGTERM end the loop between frames.
#include <svo/config.h>
#include <svo/frame_handler_mono.h>
#include <svo/frame.h>
#include <vikit/pinhole_camera.h>
#include <opencv2/opencv.hpp>
#include <sophus/se3.h>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

static volatile std::sig_atomic_t g_stop = 0;
static void on_signal(int) { g_stop = 1; }

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: svo_run CAMERA.txt IMAGES.txt TRACE.txt [--max_n_kfs=N] [--grid_size=N]\n";
    return 2;
  }
  for (int i = 4; i < argc; ++i) {
    std::string a(argv[i]);
    if (a.rfind("--max_n_kfs=", 0) == 0) svo::Config::maxNKfs() = std::atoi(a.c_str() + 12);
    else if (a.rfind("--grid_size=", 0) == 0) svo::Config::gridSize() = std::atoi(a.c_str() + 12);
    else { std::cerr << "svo_run: unknown option " << a << "\n"; return 2; }
  }
  std::ifstream cf(argv[1]);
  double w, h, fx, fy, cx, cy, d0, d1, d2, d3, d4;
  if (!(cf >> w >> h >> fx >> fy >> cx >> cy >> d0 >> d1 >> d2 >> d3 >> d4)) {
    std::cerr << "svo_run: " << argv[1] << ": expected 11 numbers\n";
    return 2;
  }
  vk::PinholeCamera cam(w, h, fx, fy, cx, cy, d0, d1, d2, d3, d4);
  svo::FrameHandlerMono vo(&cam);
  vo.start();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::ifstream list(argv[2]);
  std::ofstream trace(argv[3]);
  trace << std::setprecision(9) << std::fixed;
  std::string line;
  while (!g_stop && std::getline(list, line)) {
    std::istringstream ss(line);
    double t;
    std::string path;
    if (!(ss >> t >> path)) continue;
    cv::Mat img = cv::imread(path, 0);
    if (img.empty()) { std::cerr << "svo_run: cannot read " << path << "\n"; continue; }
    vo.addImage(img, t);
    if (vo.lastFrame() == NULL) continue;
    Sophus::SE3 T_w_f = vo.lastFrame()->T_f_w_.inverse();
    Eigen::Quaterniond q = T_w_f.unit_quaternion();
    Eigen::Vector3d p = T_w_f.translation();
    trace << t << " " << int(vo.stage()) << " " << int(vo.trackingQuality()) << " "
          << vo.lastNumObservations() << " " << p[0] << " " << p[1] << " " << p[2] << " "
          << q.x() << " " << q.y() << " " << q.z() << " " << q.w() << std::endl;
  }
  return 0;
}
