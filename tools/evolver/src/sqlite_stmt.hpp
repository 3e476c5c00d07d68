// sqlite_stmt.hpp — the project store's SQLite helpers (private to tools/evolver/src),
// shared by every record kind's file (store_*.cpp): a prepared statement that throws
// StoreError naming the database, a transaction rolled back unless committed, the
// clock the rows are stamped with, and the blob forms of float vectors and keyframes.
#pragma once

#include <sqlite3.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "mien/evolver/store_base.hpp"

namespace mien::evolver {

// A prepared statement bound to one database; finalised on scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql, const std::filesystem::path& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, std::int64_t v) { check(sqlite3_bind_int64(s_, i, v)); return *this; }
  Stmt& bind(int i, int v) { check(sqlite3_bind_int64(s_, i, v)); return *this; }
  Stmt& bind(int i, double v) { check(sqlite3_bind_double(s_, i, v)); return *this; }
  Stmt& bind(int i, const std::string& v) {
    check(sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind(int i, const std::vector<unsigned char>& v) {
    check(sqlite3_bind_blob(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& null(int i) { check(sqlite3_bind_null(s_, i)); return *this; }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
    return false;
  }
  void run() { while (step()) {} }
  void reset() { sqlite3_reset(s_); sqlite3_clear_bindings(s_); }
  std::int64_t i64(int c) { return sqlite3_column_int64(s_, c); }
  double dbl(int c) { return sqlite3_column_double(s_, c); }
  bool is_null(int c) { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  std::string text(int c) {
    const auto* t = sqlite3_column_text(s_, c);
    return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(s_, c))) : std::string();
  }
  const void* blob(int c) { return sqlite3_column_blob(s_, c); }
  int bytes(int c) { return sqlite3_column_bytes(s_, c); }

 private:
  void check(int rc) { if (rc != SQLITE_OK) fail("bind"); }
  [[noreturn]] void fail(const char* what) {
    throw StoreError(path_.string() + ": SQLite " + what + " failed: " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  const std::filesystem::path& path_;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back when an exception leaves the scope.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::filesystem::path& path) : db_(db), path_(path) { exec("BEGIN IMMEDIATE"); }
  ~Transaction() { if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr); }
  void commit() { exec("COMMIT"); done_ = true; }
 private:
  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      std::string m = err ? err : "unknown error";
      sqlite3_free(err);
      throw StoreError(path_.string() + ": " + sql + " failed: " + m);
    }
  }
  sqlite3* db_;
  const std::filesystem::path& path_;
  bool done_ = false;
};

inline std::int64_t now_unix() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Little-endian-as-the-host blobs (the store is a local working file, not an exchange format).
struct BlobWriter {
  std::vector<unsigned char> b;
  template <class T> void put(T v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void floats(const std::vector<float>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    b.insert(b.end(), p, p + v.size() * sizeof(float));
  }
};
struct BlobReader {
  const unsigned char* p;
  std::size_t n, at = 0;
  const std::string& what;
  template <class T> T get() {
    if (at + sizeof(T) > n) throw StoreError(what + ": truncated blob");
    T v;
    std::memcpy(&v, p + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::vector<float> floats(std::size_t count) {
    if (at + count * sizeof(float) > n) throw StoreError(what + ": truncated blob");
    std::vector<float> v(count);
    std::memcpy(v.data(), p + at, count * sizeof(float));
    at += count * sizeof(float);
    return v;
  }
};

// [key][control] keyframes: key count, control count, then the floats key by key.
inline std::vector<unsigned char> keyframes_blob(const std::vector<std::vector<float>>& k) {
  BlobWriter w;
  w.put<std::uint32_t>(static_cast<std::uint32_t>(k.size()));
  w.put<std::uint32_t>(k.empty() ? 0u : static_cast<std::uint32_t>(k[0].size()));
  for (const auto& key : k) w.floats(key);
  return w.b;
}

inline std::vector<std::vector<float>> keyframes_from(const void* data, int size, const std::string& what) {
  BlobReader r{static_cast<const unsigned char*>(data), static_cast<std::size_t>(size), 0, what};
  const auto keys = r.get<std::uint32_t>(), controls = r.get<std::uint32_t>();
  std::vector<std::vector<float>> k;
  for (std::uint32_t i = 0; i < keys; ++i) k.push_back(r.floats(controls));
  return k;
}

}  // namespace mien::evolver
