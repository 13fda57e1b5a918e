#pragma once
/// An SQLite VFS that gathers a connection's writes to its WAL file into few large ones.
///
/// SQLite appends each WAL frame with two write() calls, a 24-byte frame header and the page.
/// A commit of a fast session's chunks is thousands of frames, and where system calls are dear
/// (a virtual machine) those calls were a third of the writer thread's time
/// (docs/performance.md). This VFS wraps the default one; for files opened as a WAL
/// (SQLITE_OPEN_WAL) it keeps a run of consecutive writes in a buffer of its own and hands it to
/// the default VFS in one write when:
/// - SQLite syncs the file (xSync): under `synchronous = FULL`, the writer's setting
///   (database_open.cpp), every commit syncs the WAL before it publishes the new frames in the
///   wal-index, so a commit that returned is in the file, for a crash and for every other
///   connection alike; frames still buffered belong to a transaction that has not committed;
/// - a write does not continue the run (SQLite rewrites a frame in place), the run would exceed
///   the buffer, or the file is read, truncated, sized, locked, controlled or closed.
/// A failing write reports SQLite's error (SQLITE_FULL, SQLITE_IOERR_WRITE) to the call that
/// flushed, so the transaction fails as it would have without the buffer; the buffer is dropped.
/// Files that are not WALs are the default VFS's own, untouched.
/// Threads: register from any thread (once); a file is used as SQLite uses it, by one connection.

#include <cstddef>
#include <cstdint>

namespace hybridarm::core {

/// The VFS's name for sqlite3_open_v2(); registers it on the first call (not as the default).
/// Throws StoreError (kDatabase) when SQLite refuses it.
[[nodiscard]] const char* walWriteBufferVfs();

/// Bytes a WAL file's buffer holds at most (16 frames of 4 KiB pages, 32 system calls in one).
/// Not more than 128 KiB: SQLite's unix VFS takes a write's length modulo 2^17 (its pages are
/// 64 KiB at most), so a larger write would be cut short and reported as a full disk.
inline constexpr std::size_t kWalWriteBufferBytes = std::size_t{64} << 10;

/// Counts since the process started, for tests and benchmarks.
struct WalWriteBufferStats {
  std::uint64_t writes = 0;   ///< xWrite calls SQLite made on buffered WAL files
  std::uint64_t flushes = 0;  ///< writes the default VFS made for them
};
[[nodiscard]] WalWriteBufferStats walWriteBufferStats() noexcept;

}  // namespace hybridarm::core
