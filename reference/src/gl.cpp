#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <fmt/format.h>

#include <reference/gl.h>

namespace reference {

std::string_view toString(GlDriver d) {
  return d == GlDriver::Llvmpipe ? "llvmpipe" : "softpipe";
}

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("OpenGL oracle: " + what);
}

const char* kVertexShader = R"(#version 150 compatibility
in vec3 position;
in vec3 normal;
in vec2 uv;
out vec3 vNormal;
out vec2 vUv;
void main() {
  gl_Position = gl_ModelViewProjectionMatrix * vec4(position, 1.0);
  gl_ClipVertex = gl_ModelViewMatrix * vec4(position, 1.0);
  vNormal = normal;
  vUv = uv;
}
)";

// mode: 0 flat, 1 Lambert, 2 textured (times Lambert when there are normals).
const char* kFragmentShader = R"(#version 150 compatibility
uniform int mode;
uniform bool hasNormals;
uniform vec4 color;
uniform vec3 light;
uniform float ambient;
uniform sampler2D tex;
in vec3 vNormal;
in vec2 vUv;
out vec4 fragColor;
void main() {
  vec4 c = color;
  if (mode == 2)
    c = texture(tex, vUv) * color;
  if (mode >= 1 && hasNormals) {
    float len2 = dot(vNormal, vNormal);
    float cosine = len2 > 0.0 ? dot(vNormal, light) / sqrt(len2) : 0.0;
    c.rgb *= ambient + (1.0 - ambient) * max(cosine, 0.0);
  }
  fragColor = c;
}
)";

// The id pass: triangles drawn unindexed, each vertex carrying its triangle's primitive id
// as a flat attribute (gl_PrimitiveID in a fragment shader draws nothing on softpipe).
const char* kIdVertexShader = R"(#version 150 compatibility
in vec3 position;
in uint id;
flat out uint vId;
void main() {
  gl_Position = gl_ModelViewProjectionMatrix * vec4(position, 1.0);
  gl_ClipVertex = gl_ModelViewMatrix * vec4(position, 1.0);
  vId = id;
}
)";

const char* kIdFragmentShader = R"(#version 150 compatibility
flat in uint vId;
out vec4 fragColor;
void main() {
  fragColor = vec4(float(vId & 255u), float((vId >> 8) & 255u), float((vId >> 16) & 255u),
                   float(vId >> 24)) / 255.0;
}
)";

class Context {
public:
  // The first context of the process is on Mesa's surfaceless platform; a second one, for
  // the other driver, on the device platform with Mesa's software device: two displays,
  // each initialised with its own GALLIUM_DRIVER.
  Context(GlDriver driver, bool second) : driver_(driver) {
    // Mesa picks the gallium driver when the display is initialised.
    setenv("GALLIUM_DRIVER", std::string(toString(driver)).c_str(), 1);
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!getPlatformDisplay)
      fail("no EGL device can be created: eglGetPlatformDisplayEXT is missing (is libegl-mesa0 "
           "installed?)");
    if (!second) {
      display_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    } else {
      auto queryDevices =
          reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
      auto queryString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
          eglGetProcAddress("eglQueryDeviceStringEXT"));
      EGLDeviceEXT devices[16];
      EGLint count = 0;
      if (queryDevices && queryString && queryDevices(16, devices, &count))
        for (EGLint i = 0; i < count && display_ == EGL_NO_DISPLAY; ++i) {
          const char* ext = queryString(devices[i], EGL_EXTENSIONS);
          if (ext && std::strstr(ext, "EGL_MESA_device_software"))
            display_ = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        }
      if (display_ == EGL_NO_DISPLAY)
        fail(
            fmt::format("no second EGL display (Mesa's software device) for {}", toString(driver)));
    }
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor))
      fail(fmt::format("no EGL device can be created (surfaceless Mesa platform, EGL error "
                       "0x{:x}; are libegl-mesa0 and libgl1-mesa-dri installed?)",
                       eglGetError()));
    if (!eglBindAPI(EGL_OPENGL_API))
      fail("EGL cannot bind the desktop OpenGL API");
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE,
                                    EGL_PBUFFER_BIT,
                                    EGL_RENDERABLE_TYPE,
                                    EGL_OPENGL_BIT,
                                    EGL_RED_SIZE,
                                    8,
                                    EGL_GREEN_SIZE,
                                    8,
                                    EGL_BLUE_SIZE,
                                    8,
                                    EGL_ALPHA_SIZE,
                                    8,
                                    EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, configAttribs, &config, 1, &count) || count < 1)
      fail("EGL has no RGBA8 pbuffer configuration for desktop OpenGL");
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     3,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     2,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                     EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttribs);
    if (context_ == EGL_NO_CONTEXT)
      fail(fmt::format("EGL cannot create a compatibility-profile OpenGL 3.2 context (EGL error "
                       "0x{:x})",
                       eglGetError()));
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      fail("EGL cannot make the context current without a surface");
    info_.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    info_.version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    program_ = link(kVertexShader, kFragmentShader);
    idProgram_ = link(kIdVertexShader, kIdFragmentShader);
    auto loc = [&](const char* name) { return glGetUniformLocation(program_, name); };
    uniforms_ = {loc("mode"),  loc("hasNormals"), loc("color"),
                 loc("light"), loc("ambient"),    loc("tex")};
  }
  // The shading program's uniforms, looked up once.
  struct Uniforms {
    GLint mode, hasNormals, color, light, ambient, tex;
  };
  const Uniforms& uniforms() const { return uniforms_; }
  GlDriver driver() const { return driver_; }
  const GlInfo& info() const { return info_; }
  GLuint program() const { return program_; }
  GLuint idProgram() const { return idProgram_; }
  void makeCurrent() {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      fail("EGL cannot make the context current");
  }

private:
  // Throws with the info log when a shader did not compile or a program did not link.
  template <class GetIv, class GetLog>
  static void check(GLuint object, GLenum status, GetIv getiv, GetLog getLog, const char* what) {
    GLint ok = 0;
    getiv(object, status, &ok);
    if (!ok) {
      char log[2048] = {};
      getLog(object, sizeof log, nullptr, log);
      fail(fmt::format("{}: {}", what, log));
    }
  }
  static GLuint compile(GLenum type, const char* src) {
    const GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    check(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, "shader does not compile");
    return s;
  }
  static GLuint link(const char* vertex, const char* fragment) {
    const GLuint p = glCreateProgram();
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glBindAttribLocation(p, 0, "position");
    glBindAttribLocation(p, 1, "normal");
    glBindAttribLocation(p, 2, "uv");
    glBindAttribLocation(p, 3, "id");
    glBindFragDataLocation(p, 0, "fragColor");
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    check(p, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, "program does not link");
    return p;
  }

  GlDriver driver_;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  GlInfo info_;
  GLuint program_ = 0, idProgram_ = 0;
  Uniforms uniforms_{};
};

std::mutex contextMutex;
// At most one context per driver, each for the life of the process: never torn down,
// because eglTerminate unloads Mesa's driver, and what the driver leaves allocated could
// then not even be attributed by the leak checker.
Context* contexts[2] = {nullptr, nullptr};

Context& contextFor(GlDriver driver) {
  Context*& c = contexts[static_cast<int>(driver)];
  if (!c) {
    const bool second = contexts[0] || contexts[1];
    c = new Context(driver, second);
  }
  c->makeCurrent();
  return *c;
}

void checkGl(const char* what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR)
    fail(fmt::format("{}: GL error 0x{:x}", what, e));
}

// The GL objects of one frame, deleted on the way out.
struct FrameObjects {
  GLuint fbo = 0, colorRb = 0, depthRb = 0, texture = 0;
  std::vector<GLuint> buffers;
  ~FrameObjects() {
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &colorRb);
    glDeleteRenderbuffers(1, &depthRb);
    glDeleteTextures(1, &texture);
    if (!buffers.empty())
      glDeleteBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
  }
  template <class T>
  GLuint upload(GLenum target, const std::vector<T>& data) {
    GLuint b = 0;
    glGenBuffers(1, &b);
    buffers.push_back(b);
    glBindBuffer(target, b);
    glBufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(),
                 GL_STATIC_DRAW);
    return b;
  }
};

} // namespace

GlInfo glInfo(GlDriver driver) {
  std::lock_guard lock(contextMutex);
  return contextFor(driver).info();
}

struct GlRenderer::Impl {
  const scene::FrameSpec& f;
  Context& ctx;
  FrameObjects o;
  struct Buffers {
    GLuint pos = 0, nrm = 0, uv = 0, idx = 0;
    GLuint triPos = 0, triId = 0; // the id pass: unindexed corners and their triangle's id
  };
  std::vector<Buffers> bufs;

  Impl(const scene::FrameSpec& frame, Context& context) : f(frame), ctx(context) {}
  void setUp();
  void bind() {
    ctx.makeCurrent();
    glBindFramebuffer(GL_FRAMEBUFFER, o.fbo);
  }
  void pass(bool ids);
};

void GlRenderer::Impl::setUp() {
  const int W = f.width, H = f.height;
  glGenFramebuffers(1, &o.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, o.fbo);
  glGenRenderbuffers(1, &o.colorRb);
  glBindRenderbuffer(GL_RENDERBUFFER, o.colorRb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, W, H);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, o.colorRb);
  glGenRenderbuffers(1, &o.depthRb);
  glBindRenderbuffer(GL_RENDERBUFFER, o.depthRb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, W, H);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, o.depthRb);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    fail(fmt::format("a {}x{} RGBA8 + float depth framebuffer is not complete", W, H));
  glViewport(0, 0, W, H);
  glDepthRange(0.0, 1.0);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);

  // The texture, level by level as given.
  const raster::Texture& tex = *f.texture;
  glGenTextures(1, &o.texture);
  glBindTexture(GL_TEXTURE_2D, o.texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const int levels = tex.mipmapped ? static_cast<int>(tex.levels.size()) : 1;
  for (int k = 0; k < levels; ++k)
    glTexImage2D(GL_TEXTURE_2D, k, GL_RGBA8, tex.levels[k].width, tex.levels[k].height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, tex.levels[k].texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, levels - 1);
  const bool nearest = tex.filter == raster::TextureFilter::Nearest;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                  tex.mipmapped ? (nearest ? GL_NEAREST_MIPMAP_NEAREST : GL_LINEAR_MIPMAP_NEAREST)
                                : (nearest ? GL_NEAREST : GL_LINEAR));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, nearest ? GL_NEAREST : GL_LINEAR);
  const GLint wrap = tex.wrap == raster::TextureWrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  checkGl("uploading the texture");

  // Vertex buffers, once per item.
  for (const scene::FrameItem& it : f.items) {
    Buffers b;
    b.pos = o.upload(GL_ARRAY_BUFFER, it.mesh->positions);
    if (!it.mesh->normals.empty())
      b.nrm = o.upload(GL_ARRAY_BUFFER, it.mesh->normals);
    if (it.uvs)
      b.uv = o.upload(GL_ARRAY_BUFFER, *it.uvs);
    b.idx = o.upload(GL_ELEMENT_ARRAY_BUFFER, it.mesh->indices);
    std::vector<glm::vec3> corners;
    std::vector<uint32_t> ids;
    corners.reserve(it.mesh->indices.size());
    ids.reserve(it.mesh->indices.size());
    for (size_t k = 0; k < it.mesh->indices.size(); ++k) {
      corners.push_back(it.mesh->positions[it.mesh->indices[k]]);
      ids.push_back(it.primitiveBase + static_cast<uint32_t>(k / 3));
    }
    b.triPos = o.upload(GL_ARRAY_BUFFER, corners);
    b.triId = o.upload(GL_ARRAY_BUFFER, ids);
    bufs.push_back(b);
  }
  checkGl("uploading the vertex buffers");

  const GLuint prog = ctx.program();
  glUseProgram(prog);
  glUniform1i(ctx.uniforms().tex, 0);
  glUniform1f(ctx.uniforms().ambient, f.ambient);
  glActiveTexture(GL_TEXTURE0);

  // The paper's projection set-up.
  const projection::Viewing& v = f.site.viewing;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMultMatrixd(&f.site.keystone.matrix[0][0]); // glm is column-major, as GL
  glFrustum(v.nearLeft, v.nearRight, v.nearBottom, v.nearTop, v.near, v.far);
  checkGl("setting up the projection");
}

namespace {

// Vertex attribute `index` from `buffer` (`size` floats per vertex), or the constant
// (0, 0, 0, 1) when the item has no such array.
void attribute(GLuint index, GLuint buffer, GLint size) {
  if (!buffer) {
    glDisableVertexAttribArray(index);
    glVertexAttrib4f(index, 0, 0, 0, 1);
    return;
  }
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, 0, nullptr);
}

} // namespace

void GlRenderer::Impl::pass(bool ids) {
  const projection::Viewing& v = f.site.viewing;
  const Context::Uniforms& u = ctx.uniforms();
  const GLboolean colors = ids || f.colorWrites;
  glColorMask(colors, colors, colors, colors);
  const float clear = ids ? 1.0f : 0.0f; // ids: kNoPrimitive
  glClearColor(clear, clear, clear, 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE); // glClear honours the mask the last item left
  glDisable(GL_BLEND);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  for (size_t i = 0; i < f.items.size(); ++i) {
    const scene::FrameItem& it = f.items[i];
    const Buffers& b = bufs[i];
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glMultMatrixd(&v.viewFromWorld[0][0]);
    glMultMatrixd(&it.worldFromObject[0][0]);
    for (int k = 0; k < 8; ++k)
      glDisable(GL_CLIP_PLANE0 + k);
    for (size_t k = 0; k < it.planes.size() && k < 8; ++k) {
      glClipPlane(GL_CLIP_PLANE0 + static_cast<GLenum>(k), &it.planes[k][0]);
      glEnable(GL_CLIP_PLANE0 + static_cast<GLenum>(k));
    }
    const bool blended = it.blend != raster::Blend::None;
    if (ids && blended)
      continue; // a blended item leaves the id to the surface behind it
    glDepthMask(it.background || blended ? GL_FALSE : GL_TRUE);
    if (blended) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, it.blend == raster::Blend::Alpha ? GL_ONE_MINUS_SRC_ALPHA : GL_ONE);
    } else {
      glDisable(GL_BLEND);
    }
    if (it.cullBackFaces) // GL's default: counter-clockwise in window coordinates is front
      glEnable(GL_CULL_FACE);
    else
      glDisable(GL_CULL_FACE);
    if (ids) {
      glUseProgram(ctx.idProgram());
      attribute(1, 0, 3);
      attribute(2, 0, 2);
      attribute(0, b.triPos, 3);
      glBindBuffer(GL_ARRAY_BUFFER, b.triId);
      glEnableVertexAttribArray(3);
      glVertexAttribIPointer(3, 1, GL_UNSIGNED_INT, 0, nullptr);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(it.mesh->indices.size()));
      glDisableVertexAttribArray(3);
      continue;
    }
    glUseProgram(ctx.program());
    const int mode = it.shading == raster::Shading::Flat       ? 0
                     : it.shading == raster::Shading::Textured ? 2
                                                               : 1;
    glUniform1i(u.mode, mode);
    glUniform1i(u.hasNormals, b.nrm != 0);
    glUniform4f(u.color, it.color.r, it.color.g, it.color.b, it.color.a);
    const glm::vec3 l = glm::normalize(glm::vec3(it.lightObject));
    glUniform3f(u.light, l.x, l.y, l.z);
    attribute(0, b.pos, 3);
    attribute(1, b.nrm, 3);
    attribute(2, b.uv, 2);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.idx);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(it.mesh->indices.size()), GL_UNSIGNED_INT,
                   nullptr);
  }
  checkGl("drawing");
}

GlRenderer::GlRenderer(const scene::FrameSpec& frame, GlDriver driver) {
  std::lock_guard lock(contextMutex);
  impl_ = std::make_unique<Impl>(frame, contextFor(driver));
  impl_->setUp();
}

GlRenderer::~GlRenderer() {
  std::lock_guard lock(contextMutex);
  impl_->ctx.makeCurrent();
  impl_.reset();
}

std::string GlRenderer::renderer() const {
  return impl_->ctx.info().renderer + ", " + impl_->ctx.info().version;
}

void GlRenderer::draw() {
  std::lock_guard lock(contextMutex);
  impl_->bind();
  impl_->pass(false);
  glFinish();
}

void GlRenderer::readColorDepth(Image& img) {
  std::lock_guard lock(contextMutex);
  impl_->bind();
  const int W = impl_->f.width, H = impl_->f.height;
  if (img.width != W || img.height != H)
    img = Image(W, H);
  img.renderer = renderer();
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, img.color.data());
  glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, img.depth.data());
  checkGl("reading back");
}

Image GlRenderer::readBack() {
  Image img;
  readColorDepth(img);
  std::lock_guard lock(contextMutex);
  impl_->bind();
  impl_->pass(true);
  glReadPixels(0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, img.prim.data());
  checkGl("reading back the ids");
  return img;
}

Image renderGl(const scene::FrameSpec& f, GlDriver driver) {
  GlRenderer r(f, driver);
  r.draw();
  return r.readBack();
}

} // namespace reference
