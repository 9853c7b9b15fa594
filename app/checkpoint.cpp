#include "app/checkpoint.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <type_traits>

#include "app/scenario.hpp"
#include "dem/state_visit.hpp"

namespace augur::app {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'A', 'U', 'G', 'C', 'K', 'P', 'T', kCheckpointVersion};
constexpr std::size_t kMagicBytes = 7;  // without the version digit

std::string hex(std::uint64_t x) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(x));
  return b;
}

struct Header {
  char magic[8];
  std::uint64_t fingerprint, payload_bytes, checksum;
};
static_assert(sizeof(Header) == kCheckpointHeaderBytes);

// bytes 0-23 of the header: what the checksum covers before the payload
std::uint64_t header_sum(const Header& h) {
  dem::Fnv1a sum;
  sum(h.magic, sizeof h.magic);
  sum(&h.fingerprint, sizeof h.fingerprint);
  sum(&h.payload_bytes, sizeof h.payload_bytes);
  return sum.value;
}

struct CountSink {
  std::uint64_t bytes = 0;
  void operator()(const void*, std::size_t n) { bytes += n; }
};

// writes and sums in one pass
struct FileSink {
  std::ofstream& out;
  dem::Fnv1a& sum;
  void operator()(const void* p, std::size_t n) {
    out.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    sum(p, n);
  }
};

template <class Sink>
void put_payload(Sink& sink, const dem::State& s, const std::vector<double>& extra) {
  dem::ByteWriter<Sink> w{sink};
  dem::visit(w, s);
  w("extra", "extra", extra);
}

// Fills the state from the payload; the caller has checked its size and checksum,
// so a failure here is a payload laid out by another build.
struct ByteReader {
  std::istream& in;
  std::uint64_t left;  // payload bytes not read yet
  const std::string& path;
  [[noreturn]] void undecodable(const char* group, const char* name) const {
    throw ScenarioError("checkpoint '" + path + "' does not decode: its payload ends inside " + group + "." + name +
                        " although its checksum is right (written by a build with another layout of the state?): "
                        "resume it with the build that wrote it, or start the run again without --resume");
  }
  void take(void* p, std::uint64_t n, const char* group, const char* name) {
    if (n > left) undecodable(group, name);
    in.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    left -= n;
  }
  template <class T>
  void operator()(const char* group, const char* name, T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    take(&x, sizeof x, group, name);
  }
  void operator()(const char* group, const char* name, bool& x) {
    std::uint8_t b = 0;
    take(&b, 1, group, name);
    x = b != 0;
  }
  template <class T>
  void operator()(const char* group, const char* name, std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::uint64_t n = 0;
    take(&n, sizeof n, group, name);
    if (n > left / sizeof(T)) undecodable(group, name);
    v.resize(n);
    if (n) take(v.data(), n * sizeof(T), group, name);
  }
};

}  // namespace

std::uint64_t scenario_fingerprint(const std::string& text) {
  dem::Fnv1a h;
  h(text.data(), text.size());
  return h.value;
}

void write_checkpoint(const std::string& path, const dem::State& s, const std::vector<double>& extra,
                      std::uint64_t fingerprint) {
  CountSink count;
  put_payload(count, s, extra);
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.fingerprint = fingerprint;
  h.payload_bytes = count.bytes;
  dem::Fnv1a sum{header_sum(h)};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write checkpoint '" + tmp + "'");
    out.write(reinterpret_cast<const char*>(&h), sizeof h);  // checksum 0 for now
    FileSink sink{out, sum};
    put_payload(sink, s, extra);
    h.checksum = sum.value;
    out.seekp(static_cast<std::streamoff>(offsetof(Header, checksum)));
    out.write(reinterpret_cast<const char*>(&h.checksum), sizeof h.checksum);
    out.flush();
    if (!out) throw std::runtime_error("writing checkpoint '" + tmp + "' failed (disk full?)");
  }
  fs::rename(tmp, path);
}

dem::State read_checkpoint(const std::string& path, std::vector<double>* extra, std::uint64_t expected_fingerprint) {
  const std::string again = "start the run again without --resume";
  auto refuse = [&](const std::string& what) { return ScenarioError("checkpoint '" + path + "' " + what); };
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw refuse(fs::exists(path, ec) ? "is not a regular file: give the checkpoint.bin of an augur run folder, or " + again
                                      : "does not exist: give the output folder of an augur run that wrote a checkpoint, or " + again);
  std::ifstream in(path, std::ios::binary);
  const std::uint64_t size = fs::file_size(path, ec);
  if (!in || ec) throw refuse("cannot be read: check its permissions");
  Header h{};
  in.read(reinterpret_cast<char*>(&h), static_cast<std::streamsize>(std::min<std::uint64_t>(size, sizeof h)));
  const std::string shorter = "is truncated: it holds " + std::to_string(size) + " bytes, ";
  if (std::memcmp(h.magic, kMagic, std::min<std::uint64_t>(size, kMagicBytes)) != 0)
    throw refuse("is not an Augur checkpoint (it does not begin with 'AUGCKPT'): give the checkpoint.bin of an augur "
                 "run folder");
  if (size < sizeof h.magic) throw refuse(shorter + "less than its 32-byte header: " + again);
  const char v = h.magic[kMagicBytes];
  if (v != kCheckpointVersion) {
    if (v < '0' || v > '9')
      throw refuse("is not an Augur checkpoint (its format version byte is not a digit): give the checkpoint.bin of "
                   "an augur run folder");
    throw refuse(std::string("has format version ") + v + " (written by an " + (v < kCheckpointVersion ? "older" : "newer") +
                 " build); this build reads version " + kCheckpointVersion +
                 ": resume it with the build that wrote it, or " + again);
  }
  if (size < sizeof h) throw refuse(shorter + "less than its 32-byte header: " + again);
  const std::uint64_t payload = size - sizeof h;
  if (payload < h.payload_bytes)
    throw refuse(shorter + "its header announces " + std::to_string(sizeof h + h.payload_bytes) +
                 " (a copy cut short?): copy it again whole, or " + again);
  if (payload > h.payload_bytes)
    throw refuse("is damaged: it holds " + std::to_string(size) + " bytes, " + std::to_string(payload - h.payload_bytes) +
                 " more than its header announces: copy it again, or " + again);
  {
    dem::Fnv1a sum{header_sum(h)};
    std::vector<char> buf(1 << 20);
    for (std::uint64_t left = payload; left > 0;) {
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(left, buf.size()));
      in.read(buf.data(), static_cast<std::streamsize>(n));
      if (!in) throw refuse("cannot be read to its end: check the disk");
      sum(buf.data(), n);
      left -= n;
    }
    if (sum.value != h.checksum)
      throw refuse("is corrupt: the checksum of its contents is " + hex(sum.value) + ", its header says " + hex(h.checksum) +
                   " (a damaged copy or disk): copy it again, or " + again);
  }
  if (expected_fingerprint != 0 && h.fingerprint != expected_fingerprint)
    throw refuse("was written by another scenario: its scenario fingerprint is " + hex(h.fingerprint) +
                 ", the run folder's scenario.yaml gives " + hex(expected_fingerprint) +
                 " (the file was edited or replaced after the checkpoint): put back the scenario the run was started "
                 "with, or " + again);
  in.clear();
  in.seekg(static_cast<std::streamoff>(sizeof h));
  ByteReader r{in, payload, path};
  dem::State s;
  dem::visit(r, s);
  std::vector<double> more;
  r("extra", "extra", more);
  if (!in || r.left != 0)
    throw refuse("does not decode: " + std::to_string(r.left) + " bytes are left after its last field although its "
                 "checksum is right (written by a build with another layout of the state?): resume it with the build "
                 "that wrote it, or " + again);
  if (extra) *extra = std::move(more);
  return s;
}

}  // namespace augur::app
