// Saving and loading the whole learner state: a versioned binary file with a magic header
// and a CRC-32 of the payload, written to a temporary file and renamed into place.
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sticky/io/files.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"
#include "sticky/learning/learner.h"

namespace sticky::learning {
namespace {

constexpr char kMagic[8] = {'S', 'T', 'K', 'Y', 'H', 'M', 'E', 'M'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeader = 8 + 4 + 8;  // magic, version, payload size; CRC after the payload

uint32_t Crc32(const std::string& data, size_t begin, size_t end) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = begin; i < end; ++i)
    crc = table[(crc ^ static_cast<unsigned char>(data[i])) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

class Writer {
 public:
  template <class T>
  void Put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void Str(const std::string& s) {
    Put<uint32_t>(static_cast<uint32_t>(s.size()));
    out_ += s;
  }
  void V3(const Vec3& v) {
    for (int k = 0; k < 3; ++k) Put<double>(v[k]);
  }
  void Proto(const Prototype& p) {
    V3(p.p);
    V3(p.v);
    Put<double>(p.a);
    for (int k = 0; k < 4; ++k) Put<double>(p.T.coeffs()[k]);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& b, size_t pos, size_t end, std::string what)
      : b_(b), pos_(pos), end_(end), what_(std::move(what)) {}
  template <class T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string Str() {
    const uint32_t n = Get<uint32_t>();
    Need(n);
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  Vec3 V3() {
    Vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = Get<double>();
    return v;
  }
  Prototype Proto() {
    Prototype p;
    p.p = V3();
    p.v = V3();
    p.a = Get<double>();
    for (int k = 0; k < 4; ++k) p.T.coeffs()[k] = Get<double>();
    if (!p.p.allFinite() || !p.v.allFinite() || !(p.a > 0) || !p.T.coeffs().allFinite())
      Fail("a buffered prototype holds an invalid value");
    return p;
  }
  // a count that cannot exceed the bytes left (each element takes at least min_bytes)
  uint32_t Count(size_t min_bytes) {
    const uint32_t n = Get<uint32_t>();
    if (static_cast<uint64_t>(n) * min_bytes > end_ - pos_) Fail("a count exceeds the file size");
    return n;
  }
  bool AtEnd() const { return pos_ == end_; }
  [[noreturn]] void Fail(const std::string& why) const { throw io::InputError(what_ + ": " + why); }

 private:
  void Need(size_t n) const {
    if (end_ - pos_ < n) Fail("truncated payload");
  }
  const std::string& b_;
  size_t pos_, end_;
  std::string what_;
};

}  // namespace

std::string Learner::Serialize() const {
  Writer w;
  // parameters by name, so the file says what it holds
  const auto& table = ParamTable();
  w.Put<uint32_t>(static_cast<uint32_t>(table.size()));
  for (const auto& info : table) {
    w.Str(info.name);
    w.Str(params_.Get(info.name));
  }
  const LearnerStats& s = stats_;
  for (uint64_t c :
       {s.samples, s.rejected, s.at_rest, s.inserted, s.blended, s.outside, s.searches, s.cut})
    w.Put<uint64_t>(c);
  w.V3(raw_.p0);
  w.V3(raw_.p1);
  w.V3(raw_.p2);
  w.Put<int32_t>(raw_.points);
  w.V3(x_);
  w.V3(v_);
  w.V3(v_prev_);
  w.Put<int32_t>(tracked_);
  w.Put<double>(memory_err_);
  w.Put<double>(extrap_err_);
  w.Put<uint8_t>(veto_ ? 1 : 0);
  // the cached one-step candidates: a loaded learner must search exactly when this one would
  w.Put<uint8_t>(next_ ? 1 : 0);
  if (next_) {
    w.Put<uint8_t>(next_->from_memory ? 1 : 0);
    for (const Prediction* p : {&next_->remembered, &next_->extrapolated}) {
      w.V3(p->p);
      w.Put<uint8_t>(p->matched ? 1 : 0);
      w.Put<uint32_t>(p->slot);
      w.Put<float>(p->d);
    }
  }
  auto put_buffer = [&](const auto& buf) {
    w.Put<uint32_t>(static_cast<uint32_t>(buf.size()));
    for (const auto& p : buf) w.Proto(p);
  };
  put_buffer(smoothing_);
  put_buffer(delay_);
  const auto slots = memory_.ExportSlots();
  w.Put<uint32_t>(static_cast<uint32_t>(slots.size()));
  for (const auto& r : slots) {
    w.Put<uint8_t>(r.alive ? 1 : 0);
    if (!r.alive) continue;
    for (float f : r.f) w.Put<float>(f);
    w.Put<uint32_t>(r.blends);
    w.Put<uint64_t>(r.deletion);
  }
  for (const auto* list : {&memory_.HeapArray(), &memory_.FreeSlots()}) {
    w.Put<uint32_t>(static_cast<uint32_t>(list->size()));
    for (uint32_t i : *list) w.Put<uint32_t>(i);
  }
  w.Put<uint64_t>(memory_.Deletions());

  const std::string& payload = w.bytes();
  std::string file(kMagic, sizeof kMagic);
  Writer head;
  head.Put<uint32_t>(kVersion);
  head.Put<uint64_t>(payload.size());
  file += head.bytes();
  file += payload;
  Writer tail;
  tail.Put<uint32_t>(Crc32(file, kHeader, file.size()));
  file += tail.bytes();
  return file;
}

Learner Learner::Deserialize(const std::string& b, const std::string& what) {
  auto fail = [&](const std::string& why) { throw io::InputError(what + ": " + why); };
  if (b.size() < sizeof kMagic || std::memcmp(b.data(), kMagic, sizeof kMagic) != 0)
    fail("not a sticky-hands memory file (bad magic)");
  if (b.size() < kHeader + 4) fail("truncated header");
  uint32_t version;
  uint64_t size;
  std::memcpy(&version, b.data() + 8, 4);
  std::memcpy(&size, b.data() + 12, 8);
  if (version != kVersion)
    fail("format version " + std::to_string(version) + " is not supported (this build reads " +
         std::to_string(kVersion) + ")");
  if (size != b.size() - kHeader - 4)
    fail(size > b.size() - kHeader - 4 ? "truncated file" : "trailing bytes after the payload");
  uint32_t crc;
  std::memcpy(&crc, b.data() + kHeader + size, 4);
  if (crc != Crc32(b, kHeader, kHeader + size)) fail("checksum mismatch (corrupted file)");

  Reader r(b, kHeader, kHeader + size, what);
  LearnerParams params;
  const uint32_t n_params = r.Count(8);
  bool have_variant = false;
  std::vector<std::pair<std::string, std::string>> values;
  for (uint32_t i = 0; i < n_params; ++i) {
    std::string name = r.Str();
    std::string value = r.Str();
    if (name == "variant") have_variant = true;
    values.emplace_back(std::move(name), std::move(value));
  }
  if (!have_variant) r.Fail("parameters lack the variant");
  try {
    for (const auto& [name, value] : values)
      if (name == "variant") params.Set(name, value);
    for (const auto& [name, value] : values)
      if (name != "variant") params.Set(name, value);
    params.Validate();
  } catch (const ParamError& e) {
    r.Fail(std::string("bad parameters: ") + e.what());
  }

  Learner L(params);
  LearnerStats& s = L.stats_;
  for (uint64_t* c : {&s.samples, &s.rejected, &s.at_rest, &s.inserted, &s.blended, &s.outside,
                      &s.searches, &s.cut})
    *c = r.Get<uint64_t>();
  L.raw_.p0 = r.V3();
  L.raw_.p1 = r.V3();
  L.raw_.p2 = r.V3();
  L.raw_.points = r.Get<int32_t>();
  L.x_ = r.V3();
  L.v_ = r.V3();
  L.v_prev_ = r.V3();
  L.tracked_ = r.Get<int32_t>();
  L.memory_err_ = r.Get<double>();
  L.extrap_err_ = r.Get<double>();
  L.veto_ = r.Get<uint8_t>() != 0;
  if (!(L.memory_err_ >= 0.0) || !(L.extrap_err_ >= 0.0) || !std::isfinite(L.memory_err_) ||
      !std::isfinite(L.extrap_err_))
    r.Fail("bad arbiter state");
  std::vector<uint32_t> cached_slots;
  if (r.Get<uint8_t>() != 0) {
    Candidates c;
    c.from_memory = r.Get<uint8_t>() != 0;
    for (Prediction* p : {&c.remembered, &c.extrapolated}) {
      p->p = r.V3();
      p->matched = r.Get<uint8_t>() != 0;
      p->slot = r.Get<uint32_t>();
      p->d = r.Get<float>();
      if (!p->p.allFinite() || !std::isfinite(p->d)) r.Fail("bad cached prediction");
      if (p->matched) cached_slots.push_back(p->slot);
    }
    L.next_ = c;
  }
  if (L.raw_.points < 0 || L.raw_.points > 3 || L.tracked_ < 0 || L.tracked_ > 3)
    r.Fail("bad trajectory state");
  if (!L.raw_.p0.allFinite() || !L.raw_.p1.allFinite() || !L.raw_.p2.allFinite() ||
      !L.x_.allFinite() || !L.v_.allFinite() || !L.v_prev_.allFinite())
    r.Fail("the trajectory state holds a non-finite value");
  auto get_buffer = [&](auto& buf) {
    const uint32_t n = r.Count(88);
    for (uint32_t i = 0; i < n; ++i) buf.push_back(r.Proto());
  };
  get_buffer(L.smoothing_);
  get_buffer(L.delay_);
  if (L.smoothing_.size() > static_cast<size_t>(params.smoothing) ||
      L.delay_.size() > static_cast<size_t>(params.delay))
    r.Fail("a buffer is longer than its parameter");

  const uint32_t n_slots = r.Count(1);
  std::vector<PrototypeMemory::RawSlot> slots(n_slots);
  for (auto& slot : slots) {
    slot.alive = r.Get<uint8_t>() != 0;
    if (!slot.alive) continue;
    for (float& f : slot.f) f = r.Get<float>();
    slot.blends = r.Get<uint32_t>();
    slot.deletion = r.Get<uint64_t>();
  }
  std::vector<uint32_t> heap(r.Count(4));
  for (uint32_t& i : heap) i = r.Get<uint32_t>();
  std::vector<uint32_t> free_slots(r.Count(4));
  for (uint32_t& i : free_slots) i = r.Get<uint32_t>();
  const uint64_t deletions = r.Get<uint64_t>();
  if (!r.AtEnd()) r.Fail("unexpected bytes at the end of the payload");
  std::string why;
  if (!L.memory_.Import(slots, heap, free_slots, deletions, &why)) r.Fail(why);
  for (uint32_t s : cached_slots)
    if (!L.memory_.Alive(s)) r.Fail("a cached prediction names a free slot");
  return L;
}

std::string WithRepairedChecksum(std::string file) {
  if (file.size() < kHeader + 4) return file;
  // the payload runs to the last 4 bytes, whatever the size field says
  const uint64_t size = file.size() - kHeader - 4;
  std::memcpy(file.data() + 12, &size, 8);
  const uint32_t crc = Crc32(file, kHeader, kHeader + size);
  std::memcpy(file.data() + kHeader + size, &crc, 4);
  return file;
}

void Learner::Save(const std::string& path) const {
  io::WriteFileAtomic(path, Serialize());
}

void Learner::Load(const std::string& path) {
  *this = Deserialize(io::ReadInputFile(path, io::kMaxMemoryBytes, "memory file"), path);
}

}  // namespace sticky::learning
