// evalctl: ORB-SLAM2 with the viewer compiled out (dockerfiles/orb_slam2/Dockerfile).
// src/Viewer.cc and src/MapDrawer.cc (Pangolin + OpenGL drawing) are not built. These are the
// members of Viewer and MapDrawer the rest of ORB-SLAM2 calls (System constructs a MapDrawer
// for Tracking, which hands it the current camera pose; Tracking asks a viewer, if any, to
// stop and release during a reset). A Viewer is never constructed: the examples pass
// bUseViewer = false (patches/ORB_SLAM2/0003); if one were, the program stops with a message
// instead of running without the window it asked for.
#include "MapDrawer.h"
#include "Viewer.h"

#include <cstdlib>
#include <iostream>

namespace ORB_SLAM2 {

MapDrawer::MapDrawer(Map* pMap, const std::string&) : mpMap(pMap) {}

void MapDrawer::SetCurrentCameraPose(const cv::Mat&) {}

Viewer::Viewer(System*, FrameDrawer*, MapDrawer*, Tracking*, const std::string&) {
    std::cerr << "evalctl: this ORB-SLAM2 build has no viewer; pass bUseViewer = false" << std::endl;
    std::exit(2);
}

void Viewer::Run() {}
void Viewer::RequestFinish() {}
void Viewer::RequestStop() {}
bool Viewer::isFinished() { return true; }
bool Viewer::isStopped() { return true; }
void Viewer::Release() {}

}  // namespace ORB_SLAM2
