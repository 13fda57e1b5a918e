#include "core/store/wal_write_buffer.h"

#include <sqlite3.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <new>
#include <string>

#include "core/store/store_error.h"

namespace hybridarm::core {
namespace {

constexpr const char* kVfsName = "hybridarm-walbuf";

std::atomic<std::uint64_t> g_writes{0};
std::atomic<std::uint64_t> g_flushes{0};

sqlite3_vfs* g_default = nullptr;  // the VFS this one wraps, set before registration
sqlite3_vfs g_vfs{};

/// A WAL file: SQLite's file object, then the default VFS's file in the same allocation.
struct BufferedWal {
  sqlite3_file base;         // pMethods = &kMethods
  sqlite3_file* inner;       // the default VFS's file, kHeaderBytes after `base`
  unsigned char* data;       // kWalWriteBufferBytes, allocated at the first buffered write
  std::size_t size;          // bytes buffered
  sqlite3_int64 offset;      // where data[0] goes in the file
};

constexpr std::size_t kAlign = alignof(std::max_align_t);
constexpr std::size_t kHeaderBytes = (sizeof(BufferedWal) + kAlign - 1) / kAlign * kAlign;

BufferedWal* walOf(sqlite3_file* file) { return reinterpret_cast<BufferedWal*>(file); }
const sqlite3_io_methods& innerMethods(const BufferedWal* w) { return *w->inner->pMethods; }

/// Writes what is buffered; the buffer is empty afterwards, whether the write worked or not.
int flush(BufferedWal* w) {
  if (w->size == 0) return SQLITE_OK;
  const int n = static_cast<int>(w->size);
  w->size = 0;
  g_flushes.fetch_add(1, std::memory_order_relaxed);
  return innerMethods(w).xWrite(w->inner, w->data, n, w->offset);
}

int walClose(sqlite3_file* file) {
  BufferedWal* w = walOf(file);
  const int flushed = flush(w);
  const int closed = innerMethods(w).xClose(w->inner);
  delete[] w->data;
  w->data = nullptr;
  return flushed != SQLITE_OK ? flushed : closed;
}

// Writes out the buffer, then has the default VFS's file do `Method`.
template <auto Method, typename... Args>
int flushThen(sqlite3_file* file, Args... args) {
  BufferedWal* w = walOf(file);
  if (const int rc = flush(w); rc != SQLITE_OK) return rc;
  return (innerMethods(w).*Method)(w->inner, args...);
}

// Has the default VFS's file do `Method`; the buffer plays no part in it.
template <auto Method, typename... Args>
int forward(sqlite3_file* file, Args... args) {
  BufferedWal* w = walOf(file);
  return (innerMethods(w).*Method)(w->inner, args...);
}

int walWrite(sqlite3_file* file, const void* bytes, int n, sqlite3_int64 offset) {
  BufferedWal* w = walOf(file);
  g_writes.fetch_add(1, std::memory_order_relaxed);
  const auto count = static_cast<std::size_t>(n);
  if (w->size > 0 && offset == w->offset + static_cast<sqlite3_int64>(w->size) &&
      w->size + count <= kWalWriteBufferBytes) {
    std::memcpy(w->data + w->size, bytes, count);
    w->size += count;
    return SQLITE_OK;
  }
  if (const int rc = flush(w); rc != SQLITE_OK) return rc;
  if (w->data == nullptr && count < kWalWriteBufferBytes)
    w->data = new (std::nothrow) unsigned char[kWalWriteBufferBytes];
  if (w->data == nullptr || count >= kWalWriteBufferBytes) {
    g_flushes.fetch_add(1, std::memory_order_relaxed);
    return innerMethods(w).xWrite(w->inner, bytes, n, offset);
  }
  std::memcpy(w->data, bytes, count);
  w->size = count;
  w->offset = offset;
  return SQLITE_OK;
}

// A WAL file has no shared memory and is never memory-mapped by SQLite; these only forward.
int walShmMap(sqlite3_file* file, int region, int size, int extend, void volatile** out) {
  BufferedWal* w = walOf(file);
  if (innerMethods(w).iVersion < 2) return SQLITE_IOERR;
  return innerMethods(w).xShmMap(w->inner, region, size, extend, out);
}

int walShmLock(sqlite3_file* file, int offset, int n, int flags) {
  BufferedWal* w = walOf(file);
  if (innerMethods(w).iVersion < 2) return SQLITE_IOERR;
  return innerMethods(w).xShmLock(w->inner, offset, n, flags);
}

void walShmBarrier(sqlite3_file* file) {
  BufferedWal* w = walOf(file);
  if (innerMethods(w).iVersion >= 2) innerMethods(w).xShmBarrier(w->inner);
}

int walShmUnmap(sqlite3_file* file, int delete_flag) {
  BufferedWal* w = walOf(file);
  if (innerMethods(w).iVersion < 2) return SQLITE_OK;
  return innerMethods(w).xShmUnmap(w->inner, delete_flag);
}

int walFetch(sqlite3_file* file, sqlite3_int64 offset, int n, void** out) {
  BufferedWal* w = walOf(file);
  *out = nullptr;
  if (const int rc = flush(w); rc != SQLITE_OK) return rc;
  if (innerMethods(w).iVersion < 3) return SQLITE_OK;
  return innerMethods(w).xFetch(w->inner, offset, n, out);
}

int walUnfetch(sqlite3_file* file, sqlite3_int64 offset, void* p) {
  BufferedWal* w = walOf(file);
  if (innerMethods(w).iVersion < 3) return SQLITE_OK;
  return innerMethods(w).xUnfetch(w->inner, offset, p);
}

using Io = sqlite3_io_methods;
const sqlite3_io_methods kMethods = {
    3,
    walClose,
    flushThen<&Io::xRead, void*, int, sqlite3_int64>,
    walWrite,
    flushThen<&Io::xTruncate, sqlite3_int64>,
    flushThen<&Io::xSync, int>,
    flushThen<&Io::xFileSize, sqlite3_int64*>,
    flushThen<&Io::xLock, int>,
    flushThen<&Io::xUnlock, int>,
    forward<&Io::xCheckReservedLock, int*>,
    flushThen<&Io::xFileControl, int, void*>,
    forward<&Io::xSectorSize>,
    forward<&Io::xDeviceCharacteristics>,
    walShmMap,
    walShmLock,
    walShmBarrier,
    walShmUnmap,
    walFetch,
    walUnfetch,
};

int vfsOpen(sqlite3_vfs* /*vfs*/, const char* name, sqlite3_file* file, int flags,
            int* out_flags) {
  if ((flags & SQLITE_OPEN_WAL) == 0) {
    return g_default->xOpen(g_default, name, file, flags, out_flags);
  }
  BufferedWal* w = walOf(file);
  w->base.pMethods = nullptr;
  w->inner = reinterpret_cast<sqlite3_file*>(reinterpret_cast<char*>(file) + kHeaderBytes);
  w->inner->pMethods = nullptr;
  w->data = nullptr;
  w->size = 0;
  w->offset = 0;
  const int rc = g_default->xOpen(g_default, name, w->inner, flags, out_flags);
  if (rc != SQLITE_OK) {
    // SQLite closes only what this file's pMethods names; the inner file is ours to close.
    if (w->inner->pMethods != nullptr) w->inner->pMethods->xClose(w->inner);
    return rc;
  }
  w->base.pMethods = &kMethods;
  return SQLITE_OK;
}

}  // namespace

const char* walWriteBufferVfs() {
  static std::once_flag once;
  static int registered = SQLITE_ERROR;
  std::call_once(once, [] {
    g_default = sqlite3_vfs_find(nullptr);
    if (g_default == nullptr) return;
    g_vfs = *g_default;  // its other methods (and their pAppData) as they are
    g_vfs.pNext = nullptr;
    g_vfs.zName = kVfsName;
    g_vfs.szOsFile = static_cast<int>(kHeaderBytes) + g_default->szOsFile;
    g_vfs.xOpen = vfsOpen;
    registered = sqlite3_vfs_register(&g_vfs, 0);
  });
  if (registered != SQLITE_OK) {
    throw StoreError(StoreErrorKind::kDatabase,
                     std::string("SQLite refused the WAL write buffer's VFS: ") +
                         sqlite3_errstr(registered));
  }
  return kVfsName;
}

WalWriteBufferStats walWriteBufferStats() noexcept {
  return {g_writes.load(std::memory_order_relaxed), g_flushes.load(std::memory_order_relaxed)};
}

}  // namespace hybridarm::core
