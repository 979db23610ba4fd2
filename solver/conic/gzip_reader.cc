#include "solver/conic/gzip_reader.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <sstream>

namespace vertiplan::conic {

namespace {

// Canonical Huffman code: number of codes per length and symbols by code.
struct Huffman {
  std::array<uint16_t, 16> count{};
  std::array<uint16_t, 320> symbol{};
};

class Inflater {
 public:
  Inflater(const std::string& in, size_t pos, std::string* out)
      : in_(in), pos_(pos), out_(out) {}

  std::string Run() {
    int last = 0;
    do {
      int type = 0;
      if (!Bits(1, &last) || !Bits(2, &type)) return "truncated deflate data";
      std::string err;
      if (type == 0) {
        err = Stored();
      } else if (type == 1) {
        err = Fixed();
      } else if (type == 2) {
        err = Dynamic();
      } else {
        err = "invalid deflate block type";
      }
      if (!err.empty()) return err;
    } while (!last);
    return "";
  }

  size_t position() const { return pos_; }

 private:
  bool Bits(int need, int* value) {
    long v = bitbuf_;
    while (bitcnt_ < need) {
      if (pos_ >= in_.size()) return false;
      v |= static_cast<long>(static_cast<unsigned char>(in_[pos_++]))
           << bitcnt_;
      bitcnt_ += 8;
    }
    bitbuf_ = v >> need;
    bitcnt_ -= need;
    *value = static_cast<int>(v & ((1L << need) - 1));
    return true;
  }

  std::string Stored() {
    bitbuf_ = 0;
    bitcnt_ = 0;
    if (pos_ + 4 > in_.size()) return "truncated stored block";
    const unsigned len = static_cast<unsigned char>(in_[pos_]) |
                         (static_cast<unsigned char>(in_[pos_ + 1]) << 8);
    const unsigned nlen = static_cast<unsigned char>(in_[pos_ + 2]) |
                          (static_cast<unsigned char>(in_[pos_ + 3]) << 8);
    pos_ += 4;
    if (len != (~nlen & 0xffffu)) return "stored block length mismatch";
    if (pos_ + len > in_.size()) return "truncated stored block";
    out_->append(in_, pos_, len);
    pos_ += len;
    return "";
  }

  bool Decode(const Huffman& h, int* sym) {
    int code = 0, first = 0, index = 0;
    for (int len = 1; len < 16; ++len) {
      int bit = 0;
      if (!Bits(1, &bit)) return false;
      code |= bit;
      const int count = h.count[len];
      if (code - count < first) {
        *sym = h.symbol[index + (code - first)];
        return true;
      }
      index += count;
      first += count;
      first <<= 1;
      code <<= 1;
    }
    return false;
  }

  // Returns false for an over-subscribed or incomplete-but-invalid set.
  static bool Build(Huffman* h, const uint8_t* lengths, int n) {
    h->count.fill(0);
    for (int s = 0; s < n; ++s) h->count[lengths[s]]++;
    if (h->count[0] == n) return true;
    int left = 1;
    for (int len = 1; len < 16; ++len) {
      left <<= 1;
      left -= h->count[len];
      if (left < 0) return false;
    }
    std::array<uint16_t, 16> offs{};
    for (int len = 1; len < 15; ++len) {
      offs[len + 1] = offs[len] + h->count[len];
    }
    for (int s = 0; s < n; ++s) {
      if (lengths[s] != 0) h->symbol[offs[lengths[s]]++] = s;
    }
    return true;
  }

  std::string Codes(const Huffman& lencode, const Huffman& distcode) {
    static const uint16_t kLenBase[29] = {
        3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
        31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static const uint8_t kLenExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1,
                                          1, 1, 2, 2, 2, 2, 3, 3, 3, 3,
                                          4, 4, 4, 4, 5, 5, 5, 5, 0};
    static const uint16_t kDistBase[30] = {
        1,   2,   3,   4,   5,   7,    9,    13,   17,   25,
        33,  49,  65,  97,  129, 193,  257,  385,  513,  769,
        1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
    static const uint8_t kDistExtra[30] = {0, 0, 0, 0, 1, 1, 2,  2,  3,  3,
                                           4, 4, 5, 5, 6, 6, 7,  7,  8,  8,
                                           9, 9, 10, 10, 11, 11, 12, 12, 13,
                                           13};
    while (true) {
      int sym = 0;
      if (!Decode(lencode, &sym)) return "invalid literal/length code";
      if (sym < 256) {
        out_->push_back(static_cast<char>(sym));
      } else if (sym == 256) {
        return "";
      } else {
        sym -= 257;
        if (sym >= 29) return "invalid length symbol";
        int extra = 0;
        if (!Bits(kLenExtra[sym], &extra)) return "truncated length";
        const size_t len = kLenBase[sym] + extra;
        int dsym = 0;
        if (!Decode(distcode, &dsym) || dsym >= 30) {
          return "invalid distance code";
        }
        if (!Bits(kDistExtra[dsym], &extra)) return "truncated distance";
        const size_t dist = kDistBase[dsym] + extra;
        if (dist > out_->size()) return "distance too far back";
        const size_t from = out_->size() - dist;
        for (size_t k = 0; k < len; ++k) out_->push_back((*out_)[from + k]);
      }
    }
  }

  std::string Fixed() {
    uint8_t lengths[288];
    int s = 0;
    for (; s < 144; ++s) lengths[s] = 8;
    for (; s < 256; ++s) lengths[s] = 9;
    for (; s < 280; ++s) lengths[s] = 7;
    for (; s < 288; ++s) lengths[s] = 8;
    Huffman lencode, distcode;
    Build(&lencode, lengths, 288);
    for (s = 0; s < 30; ++s) lengths[s] = 5;
    Build(&distcode, lengths, 30);
    return Codes(lencode, distcode);
  }

  std::string Dynamic() {
    static const uint8_t kOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                       11, 4,  12, 3, 13, 2, 14, 1, 15};
    int nlen = 0, ndist = 0, ncode = 0;
    if (!Bits(5, &nlen) || !Bits(5, &ndist) || !Bits(4, &ncode)) {
      return "truncated dynamic header";
    }
    nlen += 257;
    ndist += 1;
    ncode += 4;
    if (nlen > 286 || ndist > 30) return "bad dynamic block counts";
    uint8_t lengths[320] = {};
    for (int i = 0; i < ncode; ++i) {
      int v = 0;
      if (!Bits(3, &v)) return "truncated code lengths";
      lengths[kOrder[i]] = static_cast<uint8_t>(v);
    }
    Huffman lencode, distcode;
    if (!Build(&lencode, lengths, 19)) return "bad code-length code";
    int index = 0;
    while (index < nlen + ndist) {
      int sym = 0;
      if (!Decode(lencode, &sym)) return "bad code-length symbol";
      if (sym < 16) {
        lengths[index++] = static_cast<uint8_t>(sym);
        continue;
      }
      int len = 0, rep = 0;
      if (sym == 16) {
        if (index == 0) return "repeat with no first length";
        len = lengths[index - 1];
        if (!Bits(2, &rep)) return "truncated repeat";
        rep += 3;
      } else if (sym == 17) {
        if (!Bits(3, &rep)) return "truncated repeat";
        rep += 3;
      } else {
        if (!Bits(7, &rep)) return "truncated repeat";
        rep += 11;
      }
      if (index + rep > nlen + ndist) return "too many code lengths";
      while (rep--) lengths[index++] = static_cast<uint8_t>(len);
    }
    if (lengths[256] == 0) return "no end-of-block code";
    if (!Build(&lencode, lengths, nlen)) return "bad literal/length code";
    if (!Build(&distcode, lengths + nlen, ndist)) return "bad distance code";
    return Codes(lencode, distcode);
  }

  const std::string& in_;
  size_t pos_;
  std::string* out_;
  long bitbuf_ = 0;
  int bitcnt_ = 0;
};

uint32_t Crc32(const char* data, size_t n) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) {
    c = table[(c ^ static_cast<unsigned char>(data[i])) & 0xff] ^ (c >> 8);
  }
  return c ^ 0xffffffffu;
}

uint32_t Le32(const std::string& s, size_t pos) {
  uint32_t v = 0;
  for (int k = 3; k >= 0; --k) {
    v = (v << 8) | static_cast<unsigned char>(s[pos + k]);
  }
  return v;
}

}  // namespace

std::string Gunzip(const std::string& in, std::string* out) {
  out->clear();
  size_t pos = 0;
  while (pos < in.size()) {
    if (in.size() - pos < 18) return "gzip: truncated member";
    if (static_cast<unsigned char>(in[pos]) != 0x1f ||
        static_cast<unsigned char>(in[pos + 1]) != 0x8b) {
      return "gzip: bad magic";
    }
    if (in[pos + 2] != 8) return "gzip: unsupported compression method";
    const int flags = static_cast<unsigned char>(in[pos + 3]);
    pos += 10;
    if (flags & 4) {  // FEXTRA
      if (pos + 2 > in.size()) return "gzip: truncated header";
      const size_t xlen = static_cast<unsigned char>(in[pos]) |
                          (static_cast<unsigned char>(in[pos + 1]) << 8);
      pos += 2 + xlen;
    }
    for (int bit : {8, 16}) {  // FNAME, FCOMMENT: zero-terminated
      if (flags & bit) {
        while (pos < in.size() && in[pos] != 0) ++pos;
        ++pos;
      }
    }
    if (flags & 2) pos += 2;  // FHCRC
    if (pos >= in.size()) return "gzip: truncated header";
    const size_t start = out->size();
    Inflater inf(in, pos, out);
    const std::string err = inf.Run();
    if (!err.empty()) return "gzip: " + err;
    pos = inf.position();
    if (pos + 8 > in.size()) return "gzip: missing trailer";
    const uint32_t crc = Le32(in, pos);
    const uint32_t isize = Le32(in, pos + 4);
    pos += 8;
    const size_t len = out->size() - start;
    if (Crc32(out->data() + start, len) != crc) return "gzip: CRC mismatch";
    if (static_cast<uint32_t>(len) != isize) return "gzip: length mismatch";
  }
  return "";
}

std::string ReadMaybeGzippedFile(const std::string& path, std::string* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "cannot open " + path;
  std::ostringstream ss;
  ss << f.rdbuf();
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  if (!gz) {
    *out = ss.str();
    return "";
  }
  return Gunzip(ss.str(), out);
}

}  // namespace vertiplan::conic
