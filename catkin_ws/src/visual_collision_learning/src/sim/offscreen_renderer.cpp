#include "visual_collision_learning/sim/offscreen_renderer.h"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace sim {

struct OffscreenRenderer::Context {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // RGBA colour buffer OSMesa draws into
  std::vector<GLuint> textures;
  std::vector<float> depth_scratch;
  std::vector<unsigned char> stencil_scratch;
};

namespace {

/// Makes the context current in this thread for the scope and releases it after, so that the next
/// call may come from another worker thread.
class CurrentContext {
 public:
  CurrentContext(OSMesaContext context, unsigned char* buffer, int width, int height) {
    if (!OSMesaMakeCurrent(context, buffer, GL_UNSIGNED_BYTE, width, height)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
    OSMesaPixelStore(OSMESA_Y_UP, 1);
  }
  ~CurrentContext() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;
};

/// Projection that maps optical-frame points onto pixel centres exactly as PinholeCamera::project
/// (OpenGL pixel i spans [i, i+1], its centre is image coordinate i). Column-major for glLoadMatrixd.
void loadProjection(const PinholeCamera& c) {
  const double w = c.width, h = c.height, n = c.near_clip, f = c.far_clip;
  double m[16] = {0};
  m[0] = 2.0 * c.fx / w;
  m[8] = 1.0 - (2.0 * c.cx + 1.0) / w;
  m[5] = 2.0 * c.fy / h;
  m[9] = (2.0 * c.cy + 1.0) / h - 1.0;
  m[10] = -(f + n) / (f - n);
  m[14] = -2.0 * f * n / (f - n);
  m[11] = -1.0;
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(m);
}

/// GL eye frame = optical frame with y and z flipped.
void loadView(const PinholeCamera& c) {
  Eigen::Isometry3d gl_from_optical = Eigen::Isometry3d::Identity();
  gl_from_optical.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Matrix4d view = (gl_from_optical * c.world_from_optical.inverse()).matrix();
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());
}

void drawBox(const RenderBox& box) {
  const Eigen::Vector3d h = 0.5 * box.size;
  const double su = 1.0 / box.texture_extent.x(), sv = 1.0 / box.texture_extent.y();
  glPushMatrix();
  glMultMatrixd(box.pose.matrix().data());
  glBegin(GL_QUADS);
  // One face per axis and sign; texture coordinates in metres / extent so texel density is uniform.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      normal[axis] = sign;
      glNormal3d(normal.x(), normal.y(), normal.z());
      const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (int k = 0; k < 4; ++k) {
        const int kk = sign > 0 ? k : 3 - k;  // counter-clockwise seen from outside
        Eigen::Vector3d p;
        p[axis] = sign * h[axis];
        p[u] = corners[kk][0] * h[u];
        p[v] = corners[kk][1] * h[v];
        // The top face (+z, the one the camera sees) maps the tile from its corner; the others are offset so
        // that the six faces of a box do not show the same patch of texture.
        const bool top = axis == 2 && sign > 0;
        const double s0 = top ? 0.0 : 0.31 * axis + 0.17 * (sign + 1), t0 = top ? 0.0 : 0.23 * axis + 0.5;
        glTexCoord2d((p[u] + h[u]) * su + s0, (p[v] + h[v]) * sv + t0);
        glVertex3d(p.x(), p.y(), p.z());
      }
    }
  }
  glEnd();
  glPopMatrix();
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(int width, int height)
    : width_(width), height_(height), context_(std::make_unique<Context>()) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("OffscreenRenderer: image size must be positive");
  context_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!context_->context) throw std::runtime_error("OSMesaCreateContextExt failed (is libosmesa6 installed?)");
  context_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  CurrentContext current(context_->context, context_->buffer.data(), width_, height_);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glEnable(GL_TEXTURE_2D);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glShadeModel(GL_SMOOTH);
  const GLfloat ambient[] = {0.45f, 0.45f, 0.45f, 1.0f};
  const GLfloat diffuse[] = {0.65f, 0.65f, 0.65f, 1.0f};
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glClearColor(0.f, 0.f, 0.f, 0.f);  // alpha 0 marks the pixels no box covers
  glClearStencil(0);
  glEnable(GL_STENCIL_TEST);
  glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
}

OffscreenRenderer::~OffscreenRenderer() {
  if (context_ && context_->context) {
    {
      CurrentContext current(context_->context, context_->buffer.data(), width_, height_);
      if (!context_->textures.empty()) glDeleteTextures(static_cast<GLsizei>(context_->textures.size()), context_->textures.data());
    }
    OSMesaDestroyContext(context_->context);
  }
}

int OffscreenRenderer::addTexture(const cv::Mat& rgb) {
  if (rgb.empty() || rgb.type() != CV_8UC3) throw std::invalid_argument("addTexture: need a non-empty CV_8UC3 image");
  const cv::Mat continuous = rgb.isContinuous() ? rgb : rgb.clone();
  CurrentContext current(context_->context, context_->buffer.data(), width_, height_);
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_TRUE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, continuous.cols, continuous.rows, 0, GL_RGB, GL_UNSIGNED_BYTE,
               continuous.data);
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) throw std::runtime_error("glTexImage2D failed, GL error " + std::to_string(error));
  context_->textures.push_back(id);
  return static_cast<int>(context_->textures.size()) - 1;
}

void OffscreenRenderer::render(const std::vector<RenderBox>& boxes, const PinholeCamera& camera,
                               RenderTarget& target, const RenderTarget* backdrop) {
  if (backdrop) {
    const cv::Size size(width_, height_);
    if (backdrop->rgb.size() != size || (!target.depth.empty() && backdrop->depth.size() != size) ||
        (!target.labels.empty() && backdrop->labels.size() != size)) {
      throw std::invalid_argument("OffscreenRenderer::render: the backdrop lacks an output the target asks for");
    }
  }
  if (camera.width != width_ || camera.height != height_) {
    throw std::invalid_argument("OffscreenRenderer::render: camera size differs from the renderer's");
  }
  CurrentContext current(context_->context, context_->buffer.data(), width_, height_);
  glViewport(0, 0, width_, height_);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  loadProjection(camera);
  loadView(camera);
  // A light at the camera, slightly off-axis, shades the box faces differently.
  const GLfloat light_dir[] = {0.3f, 0.5f, 1.0f, 0.0f};
  glPushMatrix();
  glLoadIdentity();
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glPopMatrix();
  for (const RenderBox& box : boxes) {
    if (box.texture < 0 || box.texture >= static_cast<int>(context_->textures.size())) {
      throw std::invalid_argument("OffscreenRenderer::render: unknown texture handle");
    }
    glBindTexture(GL_TEXTURE_2D, context_->textures[box.texture]);
    glColor4f(1.f, 1.f, 1.f, 1.f);
    glStencilFunc(GL_ALWAYS, box.label, 0xFF);
    drawBox(box);
  }
  glFinish();

  // OSMESA_Y_UP: row 0 is the bottom of the image, so flip while converting.
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  target.rgb.create(height_, width_, CV_8UC3);
  for (int r = 0; r < height_; ++r) {
    const unsigned char* src = context_->buffer.data() + static_cast<std::size_t>(height_ - 1 - r) * width_ * 4;
    unsigned char* dst = target.rgb.ptr<unsigned char>(r);
    const unsigned char* back = backdrop ? backdrop->rgb.ptr<unsigned char>(r) : nullptr;
    for (int c = 0; c < width_; ++c, src += 4, dst += 3) {
      const unsigned char* from = back && src[3] == 0 ? back + 3 * c : src;
      dst[0] = from[0];
      dst[1] = from[1];
      dst[2] = from[2];
    }
  }
  if (!target.depth.empty()) {
    target.depth.create(height_, width_, CV_32FC1);
    context_->depth_scratch.resize(n);
    glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, context_->depth_scratch.data());
    const double near = camera.near_clip, far = camera.far_clip;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int r = 0; r < height_; ++r) {
      const float* src = context_->depth_scratch.data() + static_cast<std::size_t>(height_ - 1 - r) * width_;
      float* dst = target.depth.ptr<float>(r);
      const unsigned char* alpha = context_->buffer.data() + static_cast<std::size_t>(height_ - 1 - r) * width_ * 4 + 3;
      const float* back = backdrop ? backdrop->depth.ptr<float>(r) : nullptr;
      for (int c = 0; c < width_; ++c) {
        const double d = src[c];
        if (back && alpha[4 * c] == 0) {
          dst[c] = back[c];
        } else {
          // Window depth -> NDC -> distance along the optical axis.
          dst[c] = d >= 1.0 ? nan : static_cast<float>(2.0 * near * far / (far + near - (2.0 * d - 1.0) * (far - near)));
        }
      }
    }
  }
  if (!target.labels.empty()) {
    target.labels.create(height_, width_, CV_8UC1);
    context_->stencil_scratch.resize(n);
    glReadPixels(0, 0, width_, height_, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, context_->stencil_scratch.data());
    for (int r = 0; r < height_; ++r) {
      const unsigned char* src = context_->stencil_scratch.data() + static_cast<std::size_t>(height_ - 1 - r) * width_;
      unsigned char* dst = target.labels.ptr<unsigned char>(r);
      if (!backdrop) {
        std::copy_n(src, width_, dst);
        continue;
      }
      const unsigned char* alpha = context_->buffer.data() + static_cast<std::size_t>(height_ - 1 - r) * width_ * 4 + 3;
      const unsigned char* back = backdrop->labels.ptr<unsigned char>(r);
      for (int c = 0; c < width_; ++c) dst[c] = alpha[4 * c] == 0 ? back[c] : src[c];
    }
  }
}

}  // namespace sim
}  // namespace visual_collision_learning
