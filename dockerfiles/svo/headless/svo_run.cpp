// svo_run: evalctl's headless driver of SVO 1.0 (rpg_svo), the benchmark loop of svo_ros
// (svo_ros/src/benchmark_node.cpp runBenchmark) without ROS. Written for evalctl
// (dockerfiles/svo); built inside SVO's own CMake project, so it gets SVO's definitions
// (-DSVO_TRACE) and flags.
//
//   svo_run <sequence_dir> <calibration.yaml> <output_dir> [--max_n_kfs=N] [--grid_size=N]
//
// Without options SVO keeps its own compiled-in defaults (svo/src/config.cpp, the non-ROS
// branch: grid_size 25, max_n_kfs 0 = keyframes never removed); an option overrides one.
// sequence_dir/rgb.txt   "timestamp relative/path.png" per frame (canonical layout, '#' comments)
// calibration.yaml       flat "key: value" (canonical schema 1): width height fx fy cx cy and
//                        k1 k2 p1 p2 k3 (OpenCV order) -> vk::PinholeCamera(d0..d4), whose
//                        distortion is OpenCV's (d0 d1 = k1 k2, d2 d3 = p1 p2, d4 = k3)
// output_dir/trajectory.txt  one TUM line "t tx ty tz qx qy qz qw" (camera-to-world,
//                        T_f_w_.inverse()) for every frame after which SVO is in
//                        STAGE_DEFAULT_FRAME (tracking), with the frame's own timestamp;
//                        flushed per line, so a run stopped by the signal ladder keeps it.
// output_dir/stages.txt  per frame fed: "index stamp stage quality n_matches n_inliers
//                        n_obs_prev n_keyframes" after addImage: SVO's stage and tracking quality (enum
//                        names); n_matches = map points the reprojection matched in this frame
//                        (-1: it did not run, e.g. relocalisation's image alignment to the
//                        closest keyframe failed); n_inliers = the frame's features that kept
//                        their point after pose optimisation; n_obs_prev = SVO's feature count
//                        of the frame before (what "Lost N features" compares with);
//                        n_keyframes = keyframes in SVO's map (max_n_kfs bounds it). Header
//                        lines "# key value" give the thresholds SVO applied. Flushed per line.
// output_dir/            SVO's trace files (Config::traceDir(), default /tmp upstream).
// Frames are fed in order and never skipped; after a loss SVO relocalises by itself (each frame
// aligned to the keyframe closest to the last tracked pose) and the driver never resets it, as
// the benchmark node. Stage changes are printed to standard output.
// SIGINT/SIGTERM end the loop between frames. Exit 0 ok, 2 bad input.
#include <svo/config.h>
#include <svo/feature.h>
#include <svo/frame.h>
#include <svo/frame_handler_mono.h>
#include <vikit/pinhole_camera.h>

#include <opencv2/opencv.hpp>

#include <Eigen/Geometry>
#include <cstdint>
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

const char* stage_name(svo::FrameHandlerBase::Stage s) {
  switch (s) {
    case svo::FrameHandlerBase::STAGE_PAUSED: return "STAGE_PAUSED";
    case svo::FrameHandlerBase::STAGE_FIRST_FRAME: return "STAGE_FIRST_FRAME";
    case svo::FrameHandlerBase::STAGE_SECOND_FRAME: return "STAGE_SECOND_FRAME";
    case svo::FrameHandlerBase::STAGE_DEFAULT_FRAME: return "STAGE_DEFAULT_FRAME";
    case svo::FrameHandlerBase::STAGE_RELOCALIZING: return "STAGE_RELOCALIZING";
  }
  return "STAGE_UNKNOWN";
}

const char* quality_name(svo::FrameHandlerBase::TrackingQuality q) {
  switch (q) {
    case svo::FrameHandlerBase::TRACKING_INSUFFICIENT: return "TRACKING_INSUFFICIENT";
    case svo::FrameHandlerBase::TRACKING_BAD: return "TRACKING_BAD";
    case svo::FrameHandlerBase::TRACKING_GOOD: return "TRACKING_GOOD";
  }
  return "TRACKING_UNKNOWN";
}

// FrameHandlerMono with read access to its reprojector's match count (a protected member).
class Handler : public svo::FrameHandlerMono {
 public:
  explicit Handler(vk::AbstractCamera* cam) : svo::FrameHandlerMono(cam) {}
  size_t& reprojectionMatches() { return reprojector_.n_matches_; }
};

bool parse_count(const std::string& arg, size_t prefix, size_t& out) {
  const char* s = arg.c_str() + prefix;
  char* end = nullptr;
  unsigned long v = std::strtoul(s, &end, 10);
  if (*s < '0' || *s > '9' || !end || *end != '\0') return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4)
    return fail("usage: svo_run <sequence_dir> <calibration.yaml> <output_dir> [--max_n_kfs=N] [--grid_size=N]");
  const std::string seq = argv[1], calib = argv[2], out = argv[3];
  for (int i = 4; i < argc; ++i) {
    std::string a(argv[i]);
    size_t v = 0;
    if (a.rfind("--max_n_kfs=", 0) == 0) {
      if (!parse_count(a, 12, v)) return fail("bad option " + a);
      svo::Config::maxNKfs() = v;
    } else if (a.rfind("--grid_size=", 0) == 0) {
      if (!parse_count(a, 12, v) || v < 1) return fail("bad option " + a);
      svo::Config::gridSize() = v;
    } else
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
  Handler vo(&cam);
  vo.start();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::cout << "svo_run: grid_size " << svo::Config::gridSize() << ", max_n_kfs "
            << svo::Config::maxNKfs() << ", max_fts " << svo::Config::maxFts()
            << ", quality_min_fts " << svo::Config::qualityMinFts() << ", quality_max_drop_fts "
            << svo::Config::qualityMaxFtsDrop() << ", " << frames.size() << " frames" << std::endl;

  std::ofstream traj((out + "/trajectory.txt").c_str());
  if (!traj) return fail("cannot write " + out + "/trajectory.txt");
  traj << std::fixed;
  std::ofstream stages((out + "/stages.txt").c_str());
  if (!stages) return fail("cannot write " + out + "/stages.txt");
  stages << std::fixed << "# index stamp stage quality n_matches n_inliers n_obs_prev n_keyframes\n"
         << "# grid_size " << svo::Config::gridSize() << "\n"
         << "# max_n_kfs " << svo::Config::maxNKfs() << "\n"
         << "# max_fts " << svo::Config::maxFts() << "\n"
         << "# quality_min_fts " << svo::Config::qualityMinFts() << "\n"
         << "# quality_max_drop_fts " << svo::Config::qualityMaxFtsDrop() << "\n"
         << "# min_pose_inliers 20" << std::endl;  // processFrame's fixed sfba_n_edges_final bound
  size_t tracked = 0;
  svo::FrameHandlerBase::Stage before = vo.stage();
  for (size_t i = 0; i < frames.size() && !g_stop; ++i) {
    const std::string path = seq + "/" + frames[i].second;
    cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) return fail("cannot read image " + path);
    const size_t obs_prev = vo.lastNumObservations();
    vo.reprojectionMatches() = SIZE_MAX;  // reprojectMap sets it when it runs
    vo.addImage(img, frames[i].first);
    const svo::FrameHandlerBase::Stage stage = vo.stage();
    const size_t matches = vo.reprojectionMatches();
    const svo::FramePtr last = vo.lastFrame();
    long inliers = -1;
    if (last != NULL) {
      inliers = 0;
      for (const svo::Feature* f : last->fts_)
        if (f->point != NULL) ++inliers;
    }
    stages << i << " " << std::setprecision(9) << frames[i].first << " " << stage_name(stage) << " "
           << quality_name(vo.trackingQuality()) << " "
           << (matches == SIZE_MAX ? -1L : static_cast<long>(matches)) << " " << inliers << " "
           << obs_prev << " " << vo.map().size() << std::endl;
    if (stage != before) {
      std::cout << "svo_run: frame " << i << " (" << std::fixed << std::setprecision(6) << frames[i].first
                << "): " << stage_name(before) << " -> " << stage_name(stage) << ", "
                << quality_name(vo.trackingQuality()) << ", matched "
                << (matches == SIZE_MAX ? std::string("-") : std::to_string(matches)) << ", inliers "
                << inliers << ", " << vo.map().size() << " keyframes" << std::endl;
      before = stage;
    }
    if (stage != svo::FrameHandlerMono::STAGE_DEFAULT_FRAME || last == NULL) continue;
    const Sophus::SE3 T_w_f = last->T_f_w_.inverse();
    const Eigen::Quaterniond q(T_w_f.rotation_matrix());
    const Eigen::Vector3d p = T_w_f.translation();
    traj << std::setprecision(9) << frames[i].first << " " << p[0] << " " << p[1]
         << " " << p[2] << " " << q.x() << " " << q.y() << " " << q.z() << " " << q.w() << std::endl;
    ++tracked;
  }
  std::cout << "svo_run: " << tracked << " of " << frames.size() << " frames tracked" << std::endl;
  return 0;
}
