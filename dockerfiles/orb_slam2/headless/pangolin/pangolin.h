// evalctl: ORB-SLAM2 with the viewer compiled out (no Pangolin, no OpenGL, no X in the image).
// The only Pangolin names left once src/Viewer.cc and src/MapDrawer.cc are not built: the
// OpenGlMatrix type in MapDrawer.h's declarations, and BindToContext in System::Shutdown
// (called only when a viewer exists, which it never does here: see viewer_off.cc).
#ifndef EVALCTL_PANGOLIN_STUB_H
#define EVALCTL_PANGOLIN_STUB_H
#include <string>
namespace pangolin {
struct OpenGlMatrix {
    double m[16];
};
inline void BindToContext(const std::string&) {}
}  // namespace pangolin
#endif
