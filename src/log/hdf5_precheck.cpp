// The HDF5 pre-checks (log/hdf5_precheck.hpp). Structures from the HDF5 File Format
// Specification (version 3.0): the superblock (II.A) gives the sizes of offsets and lengths and
// the base address; a local heap (III.D) is "HEAP", version 0, three reserved bytes, the data
// segment's size (a length), the offset of the first free block (a length; 1: none) and the data
// segment's address (an offset). A free block begins with the offset of the next one and its size.
#include "log/hdf5_precheck.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "common/errors.hpp"

namespace jaia_aie::log::hdf5 {

namespace {

constexpr unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
constexpr std::uint64_t kNoFreeBlock = 1;  // the specification's "no free block" offset

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

bool read_at(std::FILE* file, std::int64_t offset, void* out, std::size_t size) {
  return offset >= 0 && std::fseek(file, static_cast<long>(offset), SEEK_SET) == 0 &&
         std::fread(out, 1, size, file) == size;
}

/// A little-endian unsigned number of `size` bytes (1 to 8).
std::uint64_t little_endian(const unsigned char* bytes, int size) {
  std::uint64_t value = 0;
  for (int i = size - 1; i >= 0; --i) value = (value << 8) | bytes[i];
  return value;
}

struct Superblock {
  int version = 0;
  int offset_size = 8, length_size = 8;
  std::int64_t base = 0;           // the file position addresses count from
  std::int64_t root_entry = 0;     // versions 0 and 1: the root group's symbol table entry
  std::int64_t driver_field = -1;  // versions 0 and 1: the driver information block's address
};

bool read_superblock(std::FILE* file, std::int64_t at, Superblock& out) {
  unsigned char bytes[64] = {};
  if (!read_at(file, at, bytes, 24)) return false;
  const int version = out.version = bytes[8];
  int base_at = 0;
  if (version <= 1) {  // versions 0 and 1: the sizes at 13 and 14, the base after the flags
    out.offset_size = bytes[13];
    out.length_size = bytes[14];
    base_at = version == 0 ? 24 : 28;
  } else {  // versions 2 and 3
    out.offset_size = bytes[9];
    out.length_size = bytes[10];
    base_at = 12;
  }
  for (const int size : {out.offset_size, out.length_size})
    if (size != 2 && size != 4 && size != 8) return false;  // libhdf5 refuses the file itself
  // Addresses count from the superblock whatever its base field holds: libhdf5 replaces a base
  // that differs from the superblock's own address by that address (H5F__super_read), so a
  // fuzzed base must not move the walk off the structures libhdf5 reads.
  out.base = at;
  // After the base: the free-space, end-of-file and driver addresses, then the root's entry.
  out.root_entry = at + base_at + 4 * out.offset_size;
  if (version <= 1) out.driver_field = at + base_at + 3 * out.offset_size;
  return true;
}

/// Whether the data segment's bytes [from, size) all lie in one free block of the heap's list.
bool in_free_block(std::FILE* file, const Superblock& sb, std::int64_t segment,
                   std::uint64_t segment_size, std::uint64_t first_free, std::uint64_t from) {
  std::uint64_t block = first_free;
  unsigned char bytes[16] = {};
  const auto length = static_cast<std::size_t>(sb.length_size);
  // A free block holds two lengths; a list longer than the segment can hold loops.
  for (std::uint64_t n = 0; block != kNoFreeBlock && n <= segment_size / (2 * length); ++n) {
    if (block + 2 * length > segment_size ||
        !read_at(file, segment + static_cast<std::int64_t>(block), bytes, 2 * length))
      return false;
    const std::uint64_t next = little_endian(bytes, sb.length_size);
    const std::uint64_t size = little_endian(bytes + length, sb.length_size);
    if (block <= from && size <= segment_size - block && block + size == segment_size) return true;
    block = next;
  }
  return false;
}

/// The walk of the old-style groups (File Format Specification III.A.1 v1 B-trees, III.B
/// symbol table nodes, III.C symbol table entries, IV.A.1.a version 1 object headers, IV.A.2.g
/// and .r: the symbol table and continuation messages) from the root, as libhdf5 follows them to
/// find a table: every address it would read must lie in the file. libhdf5 1.10 does not check
/// an undefined or out-of-file address there before reading it (a heap address set to all ones
/// crashed it in H5F__accum_read). Structures of other kinds are left to libhdf5.
class GroupWalk {
 public:
  GroupWalk(std::FILE* file, const std::string& path, const Superblock& sb, std::int64_t size)
      : file_(file), path_(path), sb_(sb), size_(size) {}

  void run() {
    unsigned char entry[64] = {};
    if (sb_.version > 1 || !read_at(file_, sb_.root_entry, entry, entry_size())) return;
    symbol_table_entry(sb_.root_entry, entry);
    // Each structure is visited once, and the walk reads at most a few times the file's size.
    while (!headers_.empty() && reads_ < 64 + size_ / 8) {
      const std::uint64_t header = headers_.back();
      headers_.pop_back();
      object_header(header);
    }
  }

 private:
  std::size_t entry_size() const { return 2 * static_cast<std::size_t>(sb_.offset_size) + 24; }
  std::uint64_t offset(const unsigned char* at) const { return little_endian(at, sb_.offset_size); }
  std::uint64_t length(const unsigned char* at) const { return little_endian(at, sb_.length_size); }

  /// Refuses the file unless `address` (of `what`, read at byte `at`) lies in it.
  std::int64_t require(std::uint64_t address, std::int64_t at, const char* what) const {
    const auto limit = static_cast<std::uint64_t>(size_ - sb_.base);
    if (address >= limit)
      throw InputError(path_ + ": byte " + std::to_string(at) + ": a damaged HDF5 file: " + what +
                       " at address " + std::to_string(address) +
                       (address == ~std::uint64_t{0} ? " (undefined)" : "") +
                       ", outside the file (" + std::to_string(size_) + " bytes)");
    return sb_.base + static_cast<std::int64_t>(address);
  }

  bool first_visit(std::uint64_t address) { return visited_.insert(address).second; }

  bool read(std::int64_t at, unsigned char* out, std::size_t size) {
    ++reads_;
    return read_at(file_, at, out, size);
  }

  void symbol_table_entry(std::int64_t at, const unsigned char* entry) {
    const std::size_t o = static_cast<std::size_t>(sb_.offset_size);
    const auto field = [at](std::size_t k) { return at + static_cast<std::int64_t>(k); };
    require(offset(entry + o), field(o), "a group entry's object header");
    headers_.push_back(offset(entry + o));
    if (little_endian(entry + 2 * o, 4) == 1) {  // cached: the group's B-tree and name heap
      require(offset(entry + 2 * o + 8), field(2 * o + 8), "a group entry's cached B-tree");
      require(offset(entry + 3 * o + 8), field(3 * o + 8), "a group entry's cached name heap");
    }
  }

  /// libhdf5 allocates an object header's first chunk at the size the header declares before
  /// it reads it, as it does a continuation's: refused unless the chunk lies in the file.
  /// `at`: the byte that holds the size; `trailer`: what follows the chunk (v2's checksum).
  void require_first_chunk(std::int64_t at, std::int64_t chunk, std::uint64_t size,
                           std::int64_t trailer) const {
    if (size > static_cast<std::uint64_t>(std::max<std::int64_t>(size_ - chunk - trailer, 0)))
      throw InputError(path_ + ": byte " + std::to_string(at) +
                       ": a damaged HDF5 file: an object header declares " + std::to_string(size) +
                       " bytes of messages at byte " + std::to_string(chunk) +
                       ", past the end of the file (" + std::to_string(size_) + " bytes)");
  }

  void object_header(std::uint64_t address) {
    if (!first_visit(address)) return;
    const std::int64_t at = require(address, 0, "an object header");
    unsigned char prefix[34] = {};
    if (!read(at, prefix, 16)) return;
    if (std::memcmp(prefix, "OHDR", 4) == 0 && prefix[4] == 2) {
      // Version 2 (IV.A.1.b): flags bits 0-1 the width of chunk 0's size, bit 5 four times,
      // bit 4 two attribute limits, a checksum after the chunk; its messages are libhdf5's.
      const int width = 1 << (prefix[5] & 3);
      const int fields = 6 + ((prefix[5] & 0x20) != 0 ? 16 : 0) + ((prefix[5] & 0x10) != 0 ? 4 : 0);
      if (read(at, prefix, static_cast<std::size_t>(fields + width)))
        require_first_chunk(at + fields, at + fields + width, little_endian(prefix + fields, width),
                            4);
      return;
    }
    if (prefix[0] != 1) return;  // libhdf5 refuses it
    require_first_chunk(at + 8, at + 16, little_endian(prefix + 8, 4), 0);
    std::vector<std::pair<std::int64_t, std::uint64_t>> blocks{
        {at + 16, little_endian(prefix + 8, 4)}};
    for (std::size_t b = 0; b < blocks.size() && b < 64; ++b) {
      auto [position, left] = blocks[b];
      unsigned char message[8 + 32] = {};
      while (left >= 8 && read(position, message, 8)) {
        const std::uint64_t type = little_endian(message, 2), data = little_endian(message + 2, 2);
        if (8 + data > left) break;
        const std::size_t o = static_cast<std::size_t>(sb_.offset_size);
        const std::size_t need =
            type == 0x10 ? o + static_cast<std::size_t>(sb_.length_size) : 2 * o;
        // libhdf5 decodes these messages' fields whatever size the message declares (a
        // continuation of declared size 0 is read from the bytes after it), so the walk does too.
        if ((type == 0x10 || type == 0x11) && read(position + 8, message + 8, need)) {
          if (type == 0x10) {  // continuation: more messages elsewhere
            const std::int64_t more =
                require(offset(message + 8), position + 8, "an object header's continuation");
            const std::uint64_t more_size = length(message + 8 + o);
            if (more_size > static_cast<std::uint64_t>(size_ - more))
              throw InputError(path_ + ": byte " + std::to_string(position) +
                               ": a damaged HDF5 file: an object header's continuation runs past "
                               "the end of the file");
            blocks.emplace_back(more, more_size);
          } else {  // symbol table: the group's B-tree and its name heap
            require(offset(message + 8 + o), position + 8 + static_cast<std::int64_t>(o),
                    "a group's name heap");
            group_tree(offset(message + 8), position + 8, 0);
          }
        }
        position += static_cast<std::int64_t>(8 + data);
        left -= 8 + data;
      }
    }
  }

  void group_tree(std::uint64_t address, std::int64_t from, int depth) {
    const std::int64_t at = require(address, from, "a group's B-tree");
    if (depth > 32 || !first_visit(address)) return;
    const std::size_t o = static_cast<std::size_t>(sb_.offset_size);
    const std::size_t l = static_cast<std::size_t>(sb_.length_size);
    unsigned char node[8] = {};
    if (!read(at, node, 8) || std::memcmp(node, "TREE", 4) != 0 || node[4] != 0) return;
    const int level = node[5];
    const std::uint64_t children = little_endian(node + 6, 2);
    std::vector<unsigned char> keys_and_children((children + 1) * l + children * o);
    const std::int64_t first = at + 8 + 2 * static_cast<std::int64_t>(o);
    if (!read(first, keys_and_children.data(), keys_and_children.size())) return;
    for (std::uint64_t c = 0; c < children; ++c) {
      const std::size_t child_at = static_cast<std::size_t>(c) * (l + o) + l;
      const std::uint64_t child = offset(keys_and_children.data() + child_at);
      if (level > 0)
        group_tree(child, first + static_cast<std::int64_t>(child_at), depth + 1);
      else
        symbol_node(child, first + static_cast<std::int64_t>(child_at));
    }
  }

  void symbol_node(std::uint64_t address, std::int64_t from) {
    const std::int64_t at = require(address, from, "a group's symbol table node");
    if (!first_visit(address)) return;
    unsigned char node[8] = {};
    if (!read(at, node, 8) || std::memcmp(node, "SNOD", 4) != 0) return;
    const std::uint64_t symbols = little_endian(node + 6, 2);
    unsigned char entry[64] = {};
    for (std::uint64_t i = 0; i < symbols; ++i) {
      const std::int64_t entry_at = at + 8 + static_cast<std::int64_t>(i * entry_size());
      if (!read(entry_at, entry, entry_size())) return;
      symbol_table_entry(entry_at, entry);
    }
  }

  std::FILE* file_;
  const std::string& path_;
  const Superblock& sb_;
  std::int64_t size_;
  std::vector<std::uint64_t> headers_;
  std::set<std::uint64_t> visited_;
  std::int64_t reads_ = 0;
};

/// The driver information block (II.B: version, three reserved bytes, the size of its
/// information, an 8-byte driver name, the information). libhdf5 reads its 16-byte header and
/// then allocates the declared size before reading the rest (H5F__drvrinfo's final load size),
/// so a declared size past the end of the file is refused first.
void check_driver_information(std::FILE* file, const std::string& path, const Superblock& sb,
                              std::int64_t size) {
  unsigned char field[8] = {};
  if (sb.driver_field < 0 ||
      !read_at(file, sb.driver_field, field, static_cast<std::size_t>(sb.offset_size)))
    return;
  const std::uint64_t address = little_endian(field, sb.offset_size);
  const std::uint64_t undefined = ~std::uint64_t{0} >> (64 - 8 * sb.offset_size);
  if (address == undefined) return;  // no driver information: the usual case
  const std::string where = path + ": byte " + std::to_string(sb.driver_field) +
                            ": a damaged HDF5 file: the driver information block at ";
  const std::string file_size = " the file (" + std::to_string(size) + " bytes)";
  if (address >= static_cast<std::uint64_t>(size - sb.base))
    throw InputError(where + "address " + std::to_string(address) + ", outside" + file_size);
  const std::int64_t at = sb.base + static_cast<std::int64_t>(address);
  unsigned char header[16] = {};
  if (!read_at(file, at, header, sizeof header)) return;  // libhdf5 refuses a short block
  const std::uint64_t declared = little_endian(header + 4, 4);
  if (declared > static_cast<std::uint64_t>(std::max<std::int64_t>(size - at - 16, 0)))
    throw InputError(where + "byte " + std::to_string(at) + " declares " +
                     std::to_string(declared) + " bytes, past the end of" + file_size);
}

/// The file opened for a check, its superblock read and its size; false when libhdf5 will refuse
/// the file itself (no readable superblock, or addresses that count from outside the file).
bool open_for_check(const std::string& path, std::int64_t superblock, File& file, Superblock& sb,
                    std::int64_t& file_size) {
  file.reset(std::fopen(path.c_str(), "rb"));
  if (!file || !read_superblock(file.get(), superblock, sb)) return false;
  std::fseek(file.get(), 0, SEEK_END);
  file_size = std::ftell(file.get());
  return sb.base >= 0 && sb.base < file_size;
}

}  // namespace

std::int64_t find_superblock(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return -1;  // never a pipe
  const File file(std::fopen(path.c_str(), "rb"));
  if (!file) return -1;
  for (std::int64_t offset = 0; offset <= (std::int64_t{1} << 20);
       offset = offset == 0 ? 512 : offset * 2) {
    unsigned char bytes[8] = {};
    if (!read_at(file.get(), offset, bytes, 8)) break;
    if (std::memcmp(bytes, kSignature, 8) == 0) return offset;
  }
  return -1;
}

void check_group_addresses(const std::string& path, std::int64_t superblock) {
  File file;
  Superblock sb;
  std::int64_t file_size = 0;
  if (!open_for_check(path, superblock, file, sb, file_size)) return;  // libhdf5 will say why
  check_driver_information(file.get(), path, sb, file_size);           // libhdf5 reads it first
  GroupWalk(file.get(), path, sb, file_size).run();
}

void check_local_heaps(const std::string& path, std::int64_t superblock) {
  File file;
  Superblock sb;
  std::int64_t file_size = 0;
  if (!open_for_check(path, superblock, file, sb, file_size)) return;  // libhdf5 will say why
  const std::size_t header =
      8 + 2 * static_cast<std::size_t>(sb.length_size) + static_cast<std::size_t>(sb.offset_size);
  // The file a block at a time, each block overlapping the next by a heap header, so that every
  // header is seen whole once.
  constexpr std::size_t kBlock = std::size_t{1} << 20;
  std::vector<unsigned char> block(kBlock + header);
  for (std::int64_t start = 0; start < file_size; start += static_cast<std::int64_t>(kBlock)) {
    if (std::fseek(file.get(), static_cast<long>(start), SEEK_SET) != 0) return;
    const std::size_t got = std::fread(block.data(), 1, block.size(), file.get());
    const std::size_t scan = std::min(got, kBlock);
    for (std::size_t i = 0; i < scan; ++i) {
      const void* found = std::memchr(block.data() + i, 'H', scan - i);
      if (found == nullptr) break;
      i = static_cast<std::size_t>(static_cast<const unsigned char*>(found) - block.data());
      const unsigned char* h = block.data() + i;
      // libhdf5 checks the signature and the version, not the three reserved bytes.
      if (i + header > got || std::memcmp(h, "HEAP", 4) != 0 || h[4] != 0) continue;
      const std::uint64_t size = little_endian(h + 8, sb.length_size);
      const std::uint64_t first_free = little_endian(h + 8 + sb.length_size, sb.length_size);
      const std::uint64_t address = little_endian(h + 8 + 2 * sb.length_size, sb.offset_size);
      const std::int64_t at = static_cast<std::int64_t>(i) + start;
      const bool in_file = address < static_cast<std::uint64_t>(file_size - sb.base);
      const std::int64_t segment = in_file ? sb.base + static_cast<std::int64_t>(address) : 0;
      // libhdf5 allocates the declared segment before it checks the segment's address or free
      // list, and before it finds the segment running past the end of the file.
      if (size > static_cast<std::uint64_t>(file_size - segment))
        throw InputError(path + ": byte " + std::to_string(at) +
                         ": a damaged HDF5 file: the local heap of a group's link names declares " +
                         std::to_string(size) + " bytes of data" +
                         (in_file ? " at byte " + std::to_string(segment) + ", past the end of the"
                                  : ", more than the whole") +
                         " file (" + std::to_string(file_size) + " bytes)");
      if (size == 0 || !in_file || (first_free != kNoFreeBlock && first_free >= size))
        continue;  // a segment libhdf5 refuses before reading it, after a bounded allocation
      // The last NUL byte of the segment: names end there at the latest.
      std::vector<unsigned char> data(static_cast<std::size_t>(size));
      if (!read_at(file.get(), segment, data.data(), data.size())) continue;
      // libhdf5 builds the free list a node at a time and never looks for a cycle: a list that
      // loops allocates nodes until memory runs out. A list without one has at most a node per
      // two lengths of the segment.
      const auto length = static_cast<std::uint64_t>(sb.length_size);
      std::uint64_t free_block = first_free, nodes = 0;
      while (free_block != kNoFreeBlock && free_block < size && 2 * length <= size - free_block) {
        if (++nodes > size / (2 * length))
          throw InputError(path + ": byte " + std::to_string(at) +
                           ": a damaged HDF5 file: the free list of the local heap of a group's "
                           "link names (data at byte " +
                           std::to_string(segment) + ") loops");
        const std::uint64_t next = little_endian(data.data() + free_block, sb.length_size);
        const std::uint64_t block_size =
            little_endian(data.data() + free_block + length, sb.length_size);
        if (next == 0 || block_size > size - free_block) break;  // libhdf5 refuses it there
        free_block = next;
      }
      std::size_t tail = data.size();
      while (tail > 0 && data[tail - 1] != 0) --tail;
      if (tail == data.size() || in_free_block(file.get(), sb, segment, size, first_free,
                                               static_cast<std::uint64_t>(tail)))
        continue;
      throw InputError(
          path + ": byte " + std::to_string(at) +
          ": a damaged HDF5 file: the local heap of a group's link names (data at byte " +
          std::to_string(segment) + ", " + std::to_string(size) +
          " bytes) ends inside a name, without its terminating NUL byte");
    }
  }
}

}  // namespace jaia_aie::log::hdf5
