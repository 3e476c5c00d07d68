// gif.cpp — animated GIF writing with Debian's giflib (EGif* API, GifQuantizeBuffer).
#include "mien/rig/gif.hpp"

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>

#include <unistd.h>

#include <gif_lib.h>

#include "mien/rig/rig.hpp"
#include "mien/tools/write_file.hpp"

namespace mien::rig {

struct GifWriter::State {
  std::string what;
  int w = 0, h = 0, delay_cs = 0;
  // Written as every tool file is (mien/tools/write_file.hpp): a temporary file next to
  // the target, renamed over it only once complete. giflib gets a dup of its descriptor
  // and closes that one.
  std::unique_ptr<AtomicFile> file;
  GifFileType* gif = nullptr;
  std::vector<GifByteType> r, g, b, idx;

  // A failed write says why (a full disk as "disk full"); giflib says DISK_IS_FULL for
  // any short write, so errno tells what it was.
  void write_failed(int code, int saved_errno) {
    if (code != E_GIF_ERR_WRITE_FAILED && code != E_GIF_ERR_DISK_IS_FULL && code != E_GIF_ERR_CLOSE_FAILED) return;
    try {
      file->fail(saved_errno ? saved_errno : code == E_GIF_ERR_DISK_IS_FULL ? ENOSPC : EIO);
    } catch (const FileWriteError& e) {
      throw RigError(e.what());
    }
  }

  [[noreturn]] void fail(const char* step) {
    const int saved_errno = errno, code = gif->Error;
    const std::string msg = what + ": GIF " + step + " failed: " + GifErrorString(code);
    int err = 0;
    EGifCloseFile(gif, &err);
    gif = nullptr;
    write_failed(code, saved_errno);
    throw RigError(msg);
  }
};

GifWriter::GifWriter(const std::filesystem::path& path, int width, int height, int delay_cs)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.what = path.string();
  s.w = width, s.h = height, s.delay_cs = delay_cs;
  if (width <= 0 || height <= 0) throw RigError(s.what + ": GIF frames need a size");
  int err = 0;
  try {
    s.file = std::make_unique<AtomicFile>(path);
  } catch (const FileWriteError& e) {
    throw RigError(e.what());
  }
  const int fd = ::dup(s.file->fd());
  if (fd < 0) throw RigError(s.what + ": cannot create GIF: " + std::strerror(errno));
  s.gif = EGifOpenFileHandle(fd, &err);
  if (!s.gif) {
    ::close(fd);
    throw RigError(s.what + ": cannot create GIF: " + GifErrorString(err));
  }
  EGifSetGifVersion(s.gif, true);
  if (EGifPutScreenDesc(s.gif, width, height, 8, 0, nullptr) == GIF_ERROR) s.fail("screen descriptor");
  // NETSCAPE2.0 application extension: loop forever.
  unsigned char app[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
  unsigned char loop[] = {1, 0, 0};
  if (EGifPutExtensionLeader(s.gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(s.gif, sizeof app, app) == GIF_ERROR ||
      EGifPutExtensionBlock(s.gif, sizeof loop, loop) == GIF_ERROR || EGifPutExtensionTrailer(s.gif) == GIF_ERROR)
    s.fail("loop extension");
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  s.r.resize(n), s.g.resize(n), s.b.resize(n), s.idx.resize(n);
}

GifWriter::~GifWriter() {
  if (state_ && state_->gif) {
    int err = 0;
    EGifCloseFile(state_->gif, &err);
  }
}

void GifWriter::add(const Image& f) {
  State& s = *state_;
  if (!s.gif) throw RigError(s.what + ": the GIF is already closed");
  if (f.width != s.w || f.height != s.h) throw RigError(s.what + ": GIF frames differ in size");
  const std::size_t n = s.r.size();
  for (std::size_t i = 0; i < n; ++i) {
    s.r[i] = f.rgb[3 * i];
    s.g[i] = f.rgb[3 * i + 1];
    s.b[i] = f.rgb[3 * i + 2];
  }
  GifColorType colors[256];
  int size = 256;
  if (GifQuantizeBuffer(static_cast<unsigned>(s.w), static_cast<unsigned>(s.h), &size, s.r.data(), s.g.data(),
                        s.b.data(), s.idx.data(), colors) == GIF_ERROR)
    s.fail("colour quantisation");
  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSE_DO_NOT;
  gcb.UserInputFlag = false;
  gcb.DelayTime = s.delay_cs;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType ext[4];
  const std::size_t len = EGifGCBToExtension(&gcb, ext);
  if (EGifPutExtension(s.gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(len), ext) == GIF_ERROR) s.fail("frame timing");
  ColorMapObject* map = GifMakeMapObject(256, colors);
  if (!map) s.fail("colour map");
  const int rc = EGifPutImageDesc(s.gif, 0, 0, s.w, s.h, false, map);
  GifFreeMapObject(map);
  if (rc == GIF_ERROR) s.fail("image descriptor");
  for (int y = 0; y < s.h; ++y)
    if (EGifPutLine(s.gif, s.idx.data() + static_cast<std::size_t>(y) * s.w, s.w) == GIF_ERROR) s.fail("pixel data");
  ++frames_;
}

void GifWriter::finish() {
  State& s = *state_;
  if (!s.gif) return;
  int err = 0;
  errno = 0;
  const int rc = EGifCloseFile(s.gif, &err);
  s.gif = nullptr;
  if (rc == GIF_ERROR) {
    s.write_failed(err, errno);
    throw RigError(s.what + ": closing GIF failed: " + GifErrorString(err));
  }
  try {
    s.file->commit();
  } catch (const FileWriteError& e) {
    throw RigError(e.what());
  }
}

void write_gif(const std::filesystem::path& path, const std::vector<Image>& frames, int delay_cs) {
  const std::string what = path.string();
  if (frames.empty()) throw RigError(what + ": no frames to write");
  const int w = frames[0].width, h = frames[0].height;
  for (const auto& f : frames)
    if (f.width != w || f.height != h) throw RigError(what + ": GIF frames differ in size");
  GifWriter out(path, w, h, delay_cs);
  for (const auto& f : frames) out.add(f);
  out.finish();
}

}  // namespace mien::rig
