// gif.cpp — animated GIF writing with Debian's giflib (EGif* API, GifQuantizeBuffer).
#include "mien/rig/gif.hpp"

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <gif_lib.h>

#include "mien/rig/rig.hpp"
#include "mien/tools/write_file.hpp"

namespace mien::rig {

void write_gif(const std::filesystem::path& path, const std::vector<Image>& frames, int delay_cs) {
  const std::string what = path.string();
  if (frames.empty()) throw RigError(what + ": no frames to write");
  const int w = frames[0].width, h = frames[0].height;
  for (const auto& f : frames)
    if (f.width != w || f.height != h) throw RigError(what + ": GIF frames differ in size");
  int err = 0;
  // Written as every tool file is (mien/tools/write_file.hpp): a temporary file next to
  // the target, renamed over it only once complete. giflib gets a dup of its descriptor
  // and closes that one.
  std::unique_ptr<AtomicFile> file;
  try {
    file = std::make_unique<AtomicFile>(path);
  } catch (const FileWriteError& e) {
    throw RigError(e.what());
  }
  const int fd = ::dup(file->fd());
  if (fd < 0) throw RigError(what + ": cannot create GIF: " + std::strerror(errno));
  GifFileType* gif = EGifOpenFileHandle(fd, &err);
  if (!gif) {
    ::close(fd);
    throw RigError(what + ": cannot create GIF: " + GifErrorString(err));
  }
  // A failed write says why (a full disk as "disk full"); other faults name the step.
  const auto write_failed = [&](int code, int saved_errno) {
    // giflib says DISK_IS_FULL for any short write: errno tells what it was.
    if (code != E_GIF_ERR_WRITE_FAILED && code != E_GIF_ERR_DISK_IS_FULL && code != E_GIF_ERR_CLOSE_FAILED) return;
    try {
      file->fail(saved_errno ? saved_errno : code == E_GIF_ERR_DISK_IS_FULL ? ENOSPC : EIO);
    } catch (const FileWriteError& e) {
      throw RigError(e.what());
    }
  };
  auto fail = [&](const char* step) {
    const int saved_errno = errno, code = gif->Error;
    const std::string msg = what + ": GIF " + step + " failed: " + GifErrorString(code);
    EGifCloseFile(gif, &err);
    write_failed(code, saved_errno);
    throw RigError(msg);
  };
  EGifSetGifVersion(gif, true);
  if (EGifPutScreenDesc(gif, w, h, 8, 0, nullptr) == GIF_ERROR) fail("screen descriptor");
  // NETSCAPE2.0 application extension: loop forever.
  unsigned char app[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
  unsigned char loop[] = {1, 0, 0};
  if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, sizeof app, app) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, sizeof loop, loop) == GIF_ERROR || EGifPutExtensionTrailer(gif) == GIF_ERROR)
    fail("loop extension");
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<GifByteType> r(n), g(n), b(n), idx(n);
  GifColorType colors[256];
  for (const auto& f : frames) {
    for (std::size_t i = 0; i < n; ++i) {
      r[i] = f.rgb[3 * i];
      g[i] = f.rgb[3 * i + 1];
      b[i] = f.rgb[3 * i + 2];
    }
    int size = 256;
    if (GifQuantizeBuffer(static_cast<unsigned>(w), static_cast<unsigned>(h), &size, r.data(), g.data(), b.data(),
                          idx.data(), colors) == GIF_ERROR)
      fail("colour quantisation");
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = delay_cs;
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    const std::size_t len = EGifGCBToExtension(&gcb, ext);
    if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(len), ext) == GIF_ERROR) fail("frame timing");
    ColorMapObject* map = GifMakeMapObject(256, colors);
    if (!map) fail("colour map");
    const int rc = EGifPutImageDesc(gif, 0, 0, w, h, false, map);
    GifFreeMapObject(map);
    if (rc == GIF_ERROR) fail("image descriptor");
    for (int y = 0; y < h; ++y)
      if (EGifPutLine(gif, idx.data() + static_cast<std::size_t>(y) * w, w) == GIF_ERROR) fail("pixel data");
  }
  errno = 0;
  if (EGifCloseFile(gif, &err) == GIF_ERROR) {
    write_failed(err, errno);
    throw RigError(what + ": closing GIF failed: " + GifErrorString(err));
  }
  try {
    file->commit();
  } catch (const FileWriteError& e) {
    throw RigError(e.what());
  }
}

}  // namespace mien::rig
