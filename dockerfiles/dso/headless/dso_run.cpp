// dso_run: evalctl's headless driver of DSO (JakobEngel/dso). Written for evalctl
// (dockerfiles/dso): upstream's only program, dso_dataset (src/main_dso_pangolin.cpp), needs
// Pangolin and writes no trajectory with real timestamps. This one links libdso and does what
// dso_dataset does with `mode=1 nogui=1 nolog=1` and its default (linearised) playback, minus
// the viewer:
//
//   dso_run <sequence_dir> <camera.txt> <work_dir> [--k3=X] [--mode=1|2]
//           [--immature_density=X] [--point_density=X] [--min_frames=N] [--max_frames=N]
//           [--min_opt_iterations=N] [--max_opt_iterations=N]
//
// - frames: rgb.txt of the canonical sequence ("timestamp relative/path", '#' comments), in that
//   order, each read as DSO's ImageFolderReader::getImage reads a frame (IOWrap::readImageBW_8U,
//   then Undistort::undistort with exposure 1 — no exposure times — and the frame's own
//   timestamp), then FullSystem::addActiveFrame(image, index into rgb.txt);
// - camera: camera.txt in DSO's format (Undistort::getUndistorterForFile: "RadTan fx fy cx cy k1
//   k2 p1 p2" or "Pinhole fx fy cx cy 0", input size, "crop", output size). DSO's RadTan has no
//   k3; with --k3 (non-zero) the same file is read by RadTanK3 below, DSO's RadTan model plus
//   OpenCV's k3·r⁶ radial term, through DSO's own readFromFile / crop / remap;
// - no photometric calibration (TUM RGB-D and EuRoC publish none): --mode=1 (default) is
//   dso_dataset's mode=1 (setting_photometricCalibration 0, affine brightness a, b optimised
//   without prior), --mode=2 its "perfect images" mode (a, b fixed);
// - pacing: linearizeOperation (dso_dataset's default, playbackSpeed 0): each frame is tracked
//   and mapped before the next is read — unpaced and blocking, so a run does not depend on the
//   machine's speed (DSO's own reductions still run on its worker threads);
// - settings: DSO's defaults (settings.cpp; dso_dataset's preset 0 sets the same values) unless
//   an option is given; headless: disableAllDisplay, setting_logStuff false (it would rm -rf and
//   write ./logs and ./mats in the working directory);
// - resets as dso_dataset: when initialisation fails (initFailed) within the first 250 frames,
//   or a full reset is requested, the system is rebuilt and the poses so far are dropped;
//   when DSO is lost (isLost) the loop stops, as dso_dataset's does;
// - output, in work_dir: trajectory.txt — every tracked frame's camera-to-world pose as DSO
//   published it (Output3DWrapper::publishCamPose, after tracking that frame; the two frames of
//   the initialiser, which are never published that way, from publishKeyframes when they first
//   appear) as TUM lines with the frame's timestamp from rgb.txt, sorted; the frame at which DSO
//   declared itself lost gets none. result.txt — FullSystem::printResult (the keyframes' final,
//   optimised poses; stamps from rgb.txt too). status.txt — "key value" lines: frames, fed,
//   initialised, lost, first_lost_frame, resets, tracked. frame_times.txt — "stamp seconds" per
//   frame fed: the time addActiveFrame took for it (steady clock; with linearizeOperation that is
//   the frame's tracking and mapping; reading and undistorting the image excluded), written and
//   flushed after each frame, so a run stopped by a signal keeps the frames it processed.
// SIGINT/SIGTERM stop the loop between frames; mapping is finished and everything is written.
// Exit 0 ok (also when DSO did not initialise or got lost: status.txt says so), 2 bad input.

#include "FullSystem/FullSystem.h"
#include "FullSystem/HessianBlocks.h"
#include "IOWrapper/ImageRW.h"
#include "IOWrapper/Output3DWrapper.h"
#include "util/FrameShell.h"
#include "util/ImageAndExposure.h"
#include "util/MinimalImage.h"
#include "util/Undistort.h"
#include "util/globalCalib.h"
#include "util/settings.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int fail(const std::string& msg) {
  std::cerr << "dso_run: " << msg << std::endl;
  return 2;
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  size_t a = s.find_first_not_of(ws);
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(ws) - a + 1);
}

// DSO's RadTan (Undistort.cpp, UndistortRadTan::distortCoordinates) with OpenCV's third radial
// coefficient: rad = k1 r² + k2 r⁴ + k3 r⁶. The file is DSO's RadTan format (8 parameters);
// readFromFile calls distortCoordinates (virtual), which is this one: k3 is set before.
class RadTanK3 : public dso::Undistort {
 public:
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW;
  RadTanK3(const char* file, float k3) : k3_(k3) { readFromFile(file, 8, "RadTan "); }
  void distortCoordinates(float* in_x, float* in_y, float* out_x, float* out_y, int n) const override {
    const float fx = parsOrg[0], fy = parsOrg[1], cx = parsOrg[2], cy = parsOrg[3];
    const float k1 = parsOrg[4], k2 = parsOrg[5], r1 = parsOrg[6], r2 = parsOrg[7];
    const float ofx = K(0, 0), ofy = K(1, 1), ocx = K(0, 2), ocy = K(1, 2);
    for (int i = 0; i < n; i++) {
      const float ix = (in_x[i] - ocx) / ofx, iy = (in_y[i] - ocy) / ofy;
      const float mx2 = ix * ix, my2 = iy * iy, mxy = ix * iy, rho2 = mx2 + my2;
      const float rad = k1 * rho2 + k2 * rho2 * rho2 + k3_ * rho2 * rho2 * rho2;
      const float xd = ix + ix * rad + 2.0f * r1 * mxy + r2 * (rho2 + 2.0f * mx2);
      const float yd = iy + iy * rad + 2.0f * r2 * mxy + r1 * (rho2 + 2.0f * my2);
      out_x[i] = fx * xd + cx;
      out_y[i] = fy * yd + cy;
    }
  }

 private:
  float k3_;
};

struct Pose {
  Eigen::Vector3d t;
  Eigen::Quaterniond q;
};

// Records every frame's camera-to-world pose as DSO publishes it, keyed by incoming id (the
// index into rgb.txt). reset() (DSO reinitialising) drops what was recorded.
class PoseRecorder : public dso::IOWrap::Output3DWrapper {
 public:
  void publishCamPose(dso::FrameShell* frame, dso::CalibHessian*) override {
    std::lock_guard<std::mutex> l(m_);
    record(frame, true);
  }
  void publishKeyframes(std::vector<dso::FrameHessian*>& frames, bool, dso::CalibHessian*) override {
    std::lock_guard<std::mutex> l(m_);
    for (dso::FrameHessian* fh : frames)
      if (fh != nullptr && fh->shell != nullptr && !poses_.count(fh->shell->incoming_id)) record(fh->shell, false);
  }
  void reset() override {
    std::lock_guard<std::mutex> l(m_);
    poses_.clear();
  }
  std::map<int, Pose> poses() {
    std::lock_guard<std::mutex> l(m_);
    return poses_;
  }

 private:
  void record(dso::FrameShell* s, bool overwrite) {
    if (!s->poseValid) return;
    if (!overwrite && poses_.count(s->incoming_id)) return;
    const Eigen::Matrix4d T = s->camToWorld.matrix().cast<double>();
    Pose p;
    p.t = T.block<3, 1>(0, 3);
    p.q = Eigen::Quaterniond(Eigen::Matrix3d(T.block<3, 3>(0, 0))).normalized();
    if (!p.t.allFinite() || !p.q.coeffs().allFinite()) return;
    poses_[s->incoming_id] = p;
  }
  std::mutex m_;
  std::map<int, Pose> poses_;
};

bool parse_number(const std::string& v, double& out) {
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return !v.empty() && end && *end == '\0' && std::isfinite(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4)
    return fail("usage: dso_run <sequence_dir> <camera.txt> <work_dir> [--k3=X] [--mode=1|2] "
                "[--immature_density=X] [--point_density=X] [--min_frames=N] [--max_frames=N] "
                "[--min_opt_iterations=N] [--max_opt_iterations=N]");
  const std::string seq = argv[1], camera = argv[2], work = argv[3];
  double k3 = 0;
  int mode = 1;
  // Headless, no debug logs in the working directory.
  dso::disableAllDisplay = true;
  dso::setting_logStuff = false;
  for (int i = 4; i < argc; ++i) {
    const std::string a(argv[i]);
    const size_t eq = a.find('=');
    const std::string key = a.substr(0, eq);
    double v = 0;
    if (eq == std::string::npos || !parse_number(a.substr(eq + 1), v)) return fail("bad option " + a);
    const bool integral = v == std::floor(v);
    if (key == "--k3")
      k3 = v;
    else if (key == "--mode" && (v == 1 || v == 2))
      mode = int(v);
    else if (key == "--immature_density" && v > 0)
      dso::setting_desiredImmatureDensity = float(v);
    else if (key == "--point_density" && v > 0)
      dso::setting_desiredPointDensity = float(v);
    else if (key == "--min_frames" && integral && v >= 2)
      dso::setting_minFrames = int(v);
    else if (key == "--max_frames" && integral && v >= 2)
      dso::setting_maxFrames = int(v);
    else if (key == "--min_opt_iterations" && integral && v >= 0)
      dso::setting_minOptIterations = int(v);
    else if (key == "--max_opt_iterations" && integral && v >= 1)
      dso::setting_maxOptIterations = int(v);
    else
      return fail("unknown or out-of-range option " + a);
  }
  if (dso::setting_minFrames > dso::setting_maxFrames) return fail("min_frames exceeds max_frames");
  // dso_dataset's mode=1 / mode=2 (main_dso_pangolin.cpp, parseArgument).
  dso::setting_photometricCalibration = 0;
  if (mode == 1) {
    dso::setting_affineOptModeA = 0;
    dso::setting_affineOptModeB = 0;
  } else {
    dso::setting_affineOptModeA = -1;
    dso::setting_affineOptModeB = -1;
    dso::setting_minGradHistAdd = 3;
  }

  std::ifstream list((seq + "/rgb.txt").c_str());
  if (!list) return fail("cannot read " + seq + "/rgb.txt");
  std::vector<std::pair<double, std::string> > frames;
  std::string line;
  for (int n = 1; std::getline(list, line); ++n) {
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    std::istringstream ss(s);
    double t;
    std::string rel;
    if (!(ss >> t >> rel)) return fail(seq + "/rgb.txt:" + std::to_string(n) + ": expected 'timestamp path'");
    frames.push_back(std::make_pair(t, rel));
  }
  if (frames.empty()) return fail(seq + "/rgb.txt lists no frames");
  std::stable_sort(frames.begin(), frames.end(),
                   [](const std::pair<double, std::string>& a, const std::pair<double, std::string>& b) {
                     return a.first < b.first;
                   });

  if (!std::ifstream(camera.c_str())) return fail("cannot read " + camera);
  dso::Undistort* undistort = nullptr;
  if (k3 != 0) {
    std::ifstream cf(camera.c_str());
    std::string l1;
    std::getline(cf, l1);
    float p[8];
    if (std::sscanf(l1.c_str(), "RadTan %f %f %f %f %f %f %f %f", &p[0], &p[1], &p[2], &p[3], &p[4], &p[5], &p[6],
                    &p[7]) != 8)
      return fail(camera + ": --k3 needs a RadTan camera file (\"RadTan fx fy cx cy k1 k2 p1 p2\")");
    undistort = new RadTanK3(camera.c_str(), float(k3));
    if (!undistort->isValid()) return fail(camera + ": DSO could not read it (above)");
    undistort->loadPhotometricCalibration("", "", "");
  } else {
    undistort = dso::Undistort::getUndistorterForFile(camera, "", "");
    if (undistort == nullptr || !undistort->isValid()) return fail(camera + ": DSO could not read it (above)");
  }
  const Eigen::Vector2i in_size = undistort->getOriginalSize(), out_size = undistort->getSize();
  const Eigen::Matrix3f K = undistort->getK().cast<float>();
  dso::setGlobalCalib(out_size[0], out_size[1], K);
  std::cout << "dso_run: " << frames.size() << " frames, " << in_size[0] << "x" << in_size[1] << " -> " << out_size[0]
            << "x" << out_size[1] << ", fx " << K(0, 0) << " fy " << K(1, 1) << " cx " << K(0, 2) << " cy " << K(1, 2)
            << (k3 != 0 ? ", RadTan with k3" : "") << ", mode " << mode << std::endl;

  PoseRecorder* recorder = new PoseRecorder();
  dso::FullSystem* fs = new dso::FullSystem();
  fs->setGammaFunction(undistort->photometricUndist ? undistort->photometricUndist->getG() : nullptr);
  fs->linearizeOperation = true;
  fs->outputWrapper.push_back(recorder);

  std::ofstream times((work + "/frame_times.txt").c_str());
  if (!times) return fail("cannot write into " + work);
  times << std::fixed;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  size_t fed = 0;
  int lost_at = -1, resets = 0;
  for (size_t i = 0; i < frames.size() && !g_stop; ++i) {
    const std::string path = seq + "/" + frames[i].second;
    dso::MinimalImageB* raw = dso::IOWrap::readImageBW_8U(path);
    if (raw == nullptr) return fail("cannot read image " + path);
    if (raw->w != in_size[0] || raw->h != in_size[1]) {
      delete raw;
      return fail(path + ": size differs from " + camera);
    }
    dso::ImageAndExposure* img = undistort->undistort<unsigned char>(raw, 1.0f, frames[i].first);
    delete raw;
    const auto t0 = std::chrono::steady_clock::now();
    fs->addActiveFrame(img, static_cast<int>(i));
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    times << std::setprecision(9) << frames[i].first << " " << spent << std::endl;
    delete img;
    ++fed;

    if (fs->initFailed || dso::setting_fullResetRequested) {
      if (i < 250 || dso::setting_fullResetRequested) {
        std::cout << "dso_run: resetting at frame " << i << std::endl;
        std::vector<dso::IOWrap::Output3DWrapper*> wraps = fs->outputWrapper;
        delete fs;
        for (dso::IOWrap::Output3DWrapper* ow : wraps) ow->reset();
        fs = new dso::FullSystem();
        fs->setGammaFunction(undistort->photometricUndist ? undistort->photometricUndist->getG() : nullptr);
        fs->linearizeOperation = true;
        fs->outputWrapper = wraps;
        dso::setting_fullResetRequested = false;
        ++resets;
      }
    }
    if (fs->isLost) {
      lost_at = static_cast<int>(i);
      std::cout << "dso_run: lost at frame " << i << std::endl;
      break;
    }
  }
  if (g_stop) std::cout << "dso_run: stopped by a signal after " << fed << " frames" << std::endl;
  fs->blockUntilMappingIsFinished();

  const std::map<int, Pose> poses = recorder->poses();
  std::ofstream traj((work + "/trajectory.txt").c_str());
  if (!traj) return fail("cannot write into " + work);
  size_t tracked = 0;
  for (const auto& kv : poses) {
    if (kv.first < 0 || size_t(kv.first) >= fed || (lost_at >= 0 && kv.first >= lost_at)) continue;
    const Pose& p = kv.second;
    traj << std::fixed << std::setprecision(9) << frames[kv.first].first << " " << p.t[0] << " " << p.t[1] << " "
         << p.t[2] << " " << p.q.x() << " " << p.q.y() << " " << p.q.z() << " " << p.q.w() << "\n";
    ++tracked;
  }
  traj.close();
  fs->printResult(work + "/result.txt");
  const bool initialised = fs->initialized;
  std::ofstream status((work + "/status.txt").c_str());
  status << "frames " << frames.size() << "\nfed " << fed << "\ninitialised " << (initialised ? 1 : 0) << "\nlost "
         << (lost_at >= 0 ? 1 : 0) << "\nfirst_lost_frame " << lost_at << "\nresets " << resets << "\ntracked "
         << tracked << "\n";
  status.close();
  std::cout << "dso_run: " << tracked << " of " << fed << " frames with a pose" << (initialised ? "" : ", not initialised")
            << (lost_at >= 0 ? ", lost at frame " + std::to_string(lost_at) : std::string()) << ", " << resets
            << " resets" << std::endl;

  std::vector<dso::IOWrap::Output3DWrapper*> wraps = fs->outputWrapper;
  delete fs;
  for (dso::IOWrap::Output3DWrapper* ow : wraps) {
    ow->join();
    delete ow;
  }
  delete undistort;
  return 0;
}
