#include "sim/raster/osmesa_rasterizer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>

#include "core/io/check.h"

namespace trisense::sim {

namespace {

constexpr int kTextureSize = 4096;
constexpr double kNear = 0.05;
constexpr double kFar = 100.0;

std::uint8_t ToByte(float linear) {
  return static_cast<std::uint8_t>(std::clamp(LinearToSrgb(linear) + 0.5f, 0.0f, 255.0f));
}

}  // namespace

struct OsmesaRasterizer::Context {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;  // RGBA
  GLuint texture = 0;
};

OsmesaRasterizer::OsmesaRasterizer(const World& world, const core::CameraModel& camera,
                                   int supersampling)
    : world_(world), camera_(camera), n_(supersampling), context_(std::make_unique<Context>()) {
  TS_CHECK(!camera.HasDistortion())
      << "the OSMesa cross-check renders distortion-free cameras only";
  width_ = camera.width * n_;
  height_ = camera.height * n_;
  context_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  TS_CHECK(context_->ctx != nullptr) << "OSMesaCreateContextExt failed";
  context_->buffer.resize(static_cast<size_t>(width_) * height_ * 4);
  TS_CHECK(
      OSMesaMakeCurrent(context_->ctx, context_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
      << "OSMesaMakeCurrent failed";
  glGenTextures(1, &context_->texture);
}

OsmesaRasterizer::~OsmesaRasterizer() {
  if (context_->texture) glDeleteTextures(1, &context_->texture);
  OSMesaDestroyContext(context_->ctx);
}

void OsmesaRasterizer::SetCamera(const core::Rigid3d& deck_from_cam) {
  OSMesaMakeCurrent(context_->ctx, context_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
  glViewport(0, 0, width_, height_);
  // Clip coordinates straight from OpenCV camera coordinates (x right, y
  // down, z forward) for the supersampled intrinsics; pixel centres at integers.
  const double fx = camera_.fx * n_;
  const double fy = camera_.fy * n_;
  const double cx = (camera_.cx + 0.5) * n_;
  const double cy = (camera_.cy + 0.5) * n_;
  const double a = (kFar + kNear) / (kFar - kNear);
  const double b = -2.0 * kFar * kNear / (kFar - kNear);
  // Column-major 4x4.
  const double projection[16] = {2.0 * fx / width_,
                                 0,
                                 0,
                                 0,  //
                                 0,
                                 -2.0 * fy / height_,
                                 0,
                                 0,  //
                                 2.0 * cx / width_ - 1.0,
                                 1.0 - 2.0 * cy / height_,
                                 a,
                                 1,  //
                                 0,
                                 0,
                                 b,
                                 0};
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection);
  const Eigen::Matrix4d cam_from_deck = deck_from_cam.Inverse().Matrix();
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(cam_from_deck.data());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_LIGHTING);
  glShadeModel(GL_FLAT);
}

void OsmesaRasterizer::UploadDeckTexture(const core::Rigid3d& deck_from_cam) {
  // Footprint of the image on the deck plane, grown by 10 %.
  double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
  for (const auto& corner :
       {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(camera_.width - 0.5, -0.5),
        Eigen::Vector2d(-0.5, camera_.height - 0.5),
        Eigen::Vector2d(camera_.width - 0.5, camera_.height - 0.5)}) {
    const Eigen::Vector3d dir = deck_from_cam.rotation * camera_.Unproject(corner);
    TS_CHECK(dir.z() < 0.0) << "the cross-check needs a camera looking at the deck";
    const double t = -deck_from_cam.translation.z() / dir.z();
    const Eigen::Vector3d p = deck_from_cam.translation + t * dir;
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  tex_size_m_ = 1.1 * std::max(max_x - min_x, max_y - min_y);
  tex_x0_ = 0.5 * (min_x + max_x) - 0.5 * tex_size_m_;
  tex_y0_ = 0.5 * (min_y + max_y) - 0.5 * tex_size_m_;
  std::vector<std::uint8_t> texels(static_cast<size_t>(kTextureSize) * kTextureSize * 3);
  std::vector<float> xs(kTextureSize), ys(kTextureSize), grey(kTextureSize);
  const double texel = tex_size_m_ / kTextureSize;
  for (int j = 0; j < kTextureSize; ++j) {
    for (int i = 0; i < kTextureSize; ++i) {
      xs[i] = static_cast<float>(tex_x0_ + (i + 0.5) * texel);
      ys[i] = static_cast<float>(tex_y0_ + (j + 0.5) * texel);
    }
    world_.texture().GreyLevels(xs.data(), ys.data(), kTextureSize, 1, grey.data());
    for (int i = 0; i < kTextureSize; ++i) {
      std::uint8_t* t = &texels[(static_cast<size_t>(j) * kTextureSize + i) * 3];
      t[0] = ToByte(grey[i] * kConcreteTint.r);
      t[1] = ToByte(grey[i] * kConcreteTint.g);
      t[2] = ToByte(grey[i] * kConcreteTint.b);
    }
  }
  glBindTexture(GL_TEXTURE_2D, context_->texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_TRUE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, kTextureSize, kTextureSize, 0, GL_RGB, GL_UNSIGNED_BYTE,
               texels.data());
}

void OsmesaRasterizer::DrawDeck() {
  glEnable(GL_TEXTURE_2D);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  glBindTexture(GL_TEXTURE_2D, context_->texture);
  const double x1 = tex_x0_ + tex_size_m_;
  const double y1 = tex_y0_ + tex_size_m_;
  if (world_.surface().flat()) {
    glBegin(GL_QUADS);
    glTexCoord2d(0, 0);
    glVertex3d(tex_x0_, tex_y0_, 0);
    glTexCoord2d(1, 0);
    glVertex3d(x1, tex_y0_, 0);
    glTexCoord2d(1, 1);
    glVertex3d(x1, y1, 0);
    glTexCoord2d(0, 1);
    glVertex3d(tex_x0_, y1, 0);
  } else {
    // The deck's mesh over the textured square, the texture by (x, y).
    std::vector<Eigen::Vector3f> vertices;
    std::vector<Eigen::Vector3i> triangles;
    world_.surface().Mesh(tex_x0_, x1, tex_y0_, y1, &vertices, &triangles);
    glBegin(GL_TRIANGLES);
    for (const Eigen::Vector3i& t : triangles) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f& v = vertices[t[k]];
        glTexCoord2d((v.x() - tex_x0_) / tex_size_m_, (v.y() - tex_y0_) / tex_size_m_);
        glVertex3d(v.x(), v.y(), v.z());
      }
    }
  }
  glEnd();
  glDisable(GL_TEXTURE_2D);
}

void OsmesaRasterizer::DrawPlates(bool labels_only) {
  const double cell = world_.catalogue().checker_cell_m;
  for (const Plate& p : world_.plates()) {
    const auto to_deck = [&](double u, double v, double z) {
      const Eigen::Vector3d q = p.ToDeck(u, v, z);
      glVertex3d(q.x(), q.y(), q.z());
    };
    const double hu = 0.5 * p.length_m;
    const double hv = 0.5 * p.width_m;
    glBegin(GL_QUADS);
    if (labels_only) {
      glColor3ub(static_cast<GLubyte>(p.id + 1), 0, 0);
      to_deck(-hu, -hv, p.thickness_m);
      to_deck(hu, -hv, p.thickness_m);
      to_deck(hu, hv, p.thickness_m);
      to_deck(-hu, hv, p.thickness_m);
    } else {
      const int nu = static_cast<int>(std::ceil(p.length_m / cell - 1e-9));
      const int nv = static_cast<int>(std::ceil(p.width_m / cell - 1e-9));
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
          const double u0 = -hu + i * cell, u1 = std::min(hu, u0 + cell);
          const double v0 = -hv + j * cell, v1 = std::min(hv, v0 + cell);
          // The cell's colour, sampled near its corner (its centre is the dot).
          const Rgb c = world_.PlateTopAlbedo(p, u0 + 0.1 * (u1 - u0), v0 + 0.1 * (v1 - v0));
          glColor3ub(ToByte(c.r), ToByte(c.g), ToByte(c.b));
          to_deck(u0, v0, p.thickness_m);
          to_deck(u1, v0, p.thickness_m);
          to_deck(u1, v1, p.thickness_m);
          to_deck(u0, v1, p.thickness_m);
        }
      }
      glEnd();
      // The square dots, just above the cells.
      const double r = 0.5 * world_.catalogue().dot_diameter_m;
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
          const double uc = -hu + (i + 0.5) * cell, vc = -hv + (j + 0.5) * cell;
          const Rgb c = world_.PlateTopAlbedo(p, uc, vc);
          glColor3ub(ToByte(c.r), ToByte(c.g), ToByte(c.b));
          glBegin(GL_QUADS);
          to_deck(uc - r, vc - r, p.thickness_m + 1e-5);
          to_deck(uc + r, vc - r, p.thickness_m + 1e-5);
          to_deck(uc + r, vc + r, p.thickness_m + 1e-5);
          to_deck(uc - r, vc + r, p.thickness_m + 1e-5);
          glEnd();
        }
      }
      glBegin(GL_QUADS);
      const Rgb side = world_.PlateSideAlbedo();
      glColor3ub(ToByte(side.r), ToByte(side.g), ToByte(side.b));
      const double us[4] = {-hu, hu, hu, -hu};
      const double vs[4] = {-hv, -hv, hv, hv};
      for (int k = 0; k < 4; ++k) {
        const int l = (k + 1) % 4;
        to_deck(us[k], vs[k], p.thickness_m);
        to_deck(us[l], vs[l], p.thickness_m);
        to_deck(us[l], vs[l], 0.0);
        to_deck(us[k], vs[k], 0.0);
      }
    }
    glEnd();
  }
}

core::ImageRgb8 OsmesaRasterizer::Render(const core::Rigid3d& deck_from_cam) {
  SetCamera(deck_from_cam);
  UploadDeckTexture(deck_from_cam);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  DrawDeck();
  DrawPlates(false);
  glFinish();
  // Box-filter the supersampled buffer; OpenGL rows run bottom to top.
  core::ImageRgb8 image(camera_.width, camera_.height);
  const int samples = n_ * n_;
  for (int v = 0; v < camera_.height; ++v) {
    for (int u = 0; u < camera_.width; ++u) {
      int acc[3] = {0, 0, 0};
      for (int j = 0; j < n_; ++j) {
        const int row = height_ - 1 - (v * n_ + j);
        for (int i = 0; i < n_; ++i) {
          const std::uint8_t* px =
              &context_->buffer[(static_cast<size_t>(row) * width_ + u * n_ + i) * 4];
          for (int c = 0; c < 3; ++c) acc[c] += px[c];
        }
      }
      for (int c = 0; c < 3; ++c)
        image.Pixel(u, v)[c] = static_cast<std::uint8_t>((acc[c] + samples / 2) / samples);
    }
  }
  return image;
}

std::vector<float> OsmesaRasterizer::PlateTopCoverage(const core::Rigid3d& deck_from_cam) {
  SetCamera(deck_from_cam);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  DrawPlates(true);
  glFinish();
  std::vector<float> coverage(static_cast<size_t>(camera_.width) * camera_.height, 0.0f);
  const int samples = n_ * n_;
  for (int v = 0; v < camera_.height; ++v) {
    for (int u = 0; u < camera_.width; ++u) {
      int top = 0;
      for (int j = 0; j < n_; ++j) {
        const int row = height_ - 1 - (v * n_ + j);
        for (int i = 0; i < n_; ++i)
          top += context_->buffer[(static_cast<size_t>(row) * width_ + u * n_ + i) * 4] != 0;
      }
      coverage[static_cast<size_t>(v) * camera_.width + u] =
          static_cast<float>(top) / static_cast<float>(samples);
    }
  }
  return coverage;
}

}  // namespace trisense::sim
