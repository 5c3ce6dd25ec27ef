// The trace reader against truncated, corrupted and hand-made traces: every
// bad input is an error naming the offset, never a crash (these tests also
// run under ASan and UBSan).
#include "workloads/trace_reader.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/workloads/trace_test_util.h"
#include "workloads/trace_replay.h"

namespace vpsim {
namespace {

using testing::TraceBuilder;
using trace::CallId;
using trace::PointerKind;

class TraceReaderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = new std::string(testing::TempPath("reader_small.vpt"));
    testing::RecordSmallProgram(*path_);
    bytes_ = new std::vector<uint8_t>(testing::ReadBytes(*path_));
  }
  static void TearDownTestSuite() {
    std::remove(path_->c_str());
    delete path_;
    delete bytes_;
  }
  static std::string* path_;
  static std::vector<uint8_t>* bytes_;
};
std::string* TraceReaderTest::path_ = nullptr;
std::vector<uint8_t>* TraceReaderTest::bytes_ = nullptr;

Status Parse(const std::vector<uint8_t>& bytes, Trace* trace) {
  return ParseTrace(bytes, "t.vpt", trace);
}

TEST_F(TraceReaderTest, ReadsWhatTheRecorderWrote) {
  Trace trace;
  Status s = ReadTrace(*path_, &trace);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(trace.frames, 3u);
  EXPECT_EQ(trace.chip_name, "geforce2");
  EXPECT_GT(trace.calls.size(), 50u);
  // The client-memory draws carry what they read.
  int client_arrays = 0, client_elements = 0;
  for (const TraceCall& c : trace.calls) {
    if (c.id == CallId::kDrawArrays && c.has_vertices) {
      ++client_arrays;
      EXPECT_EQ(c.vertices.size(),
                6u * 12);  // 6 vertices from 3 on, stride removed
    }
    if (c.id == CallId::kDrawElements && c.has_vertices) {
      ++client_elements;
      EXPECT_EQ(c.indices.size(), 6u);
      EXPECT_EQ(c.vertices.size(), 6u * 12);  // vertices 0..5
    }
  }
  EXPECT_EQ(client_arrays, 3);
  EXPECT_EQ(client_elements, 3);
}

TEST_F(TraceReaderTest, EveryTruncationIsAnErrorWithAnOffset) {
  for (size_t length = 0; length < bytes_->size(); ++length) {
    Trace trace;
    Status s = ParseTrace(std::span<const uint8_t>(bytes_->data(), length),
                          "t.vpt", &trace);
    ASSERT_FALSE(s.ok()) << "length " << length;
    ASSERT_NE(s.message().find("t.vpt: offset "), std::string::npos)
        << s.message();
  }
}

// CRC-32 finds every error burst of up to 32 bits, so every flipped byte is
// an error, wherever it lands.
TEST_F(TraceReaderTest, EveryRandomByteFlipIsAnError) {
  std::mt19937 random(20261213);
  std::uniform_int_distribution<size_t> where(0, bytes_->size() - 1);
  std::uniform_int_distribution<int> bits(1, 255);
  for (int i = 0; i < 3000; ++i) {
    std::vector<uint8_t> bytes = *bytes_;
    const size_t at = where(random);
    bytes[at] ^= uint8_t(bits(random));
    Trace trace;
    Status s = Parse(bytes, &trace);
    ASSERT_FALSE(s.ok()) << "byte " << at;
    ASSERT_NE(s.message().find("offset "), std::string::npos) << s.message();
  }
}

// With the checksums recomputed, flips reach the decoder's own checks: each
// is an error or a trace that reads, and a trace that reads replays without
// a crash (the API refuses what is wrong in it).
TEST_F(TraceReaderTest, FlipsBehindValidChecksumsReadOrFailAndReplaySafely) {
  std::mt19937 random(7);
  std::uniform_int_distribution<size_t> where(trace::kFileHeaderBytes,
                                              bytes_->size() - 1);
  std::uniform_int_distribution<int> bits(1, 255);
  int read = 0, rejected = 0;
  for (int i = 0; i < 400; ++i) {
    std::vector<uint8_t> bytes = *bytes_;
    bytes[where(random)] ^= uint8_t(bits(random));
    testing::FixChecksums(&bytes);
    Trace trace;
    trace.name = "t.vpt";
    Status s = Parse(bytes, &trace);
    if (!s.ok()) {
      ++rejected;
      ASSERT_NE(s.message().find("offset "), std::string::npos) << s.message();
      continue;
    }
    ++read;
    ReplayResult result;
    (void)ReplayTrace(trace, ReplayOptions(), &result);
  }
  EXPECT_GT(read, 0);
  EXPECT_GT(rejected, 0);
}

TEST(TraceReaderHeaderTest, RejectsMalformedHeaders) {
  struct Case {
    std::vector<uint8_t> bytes;
    const char* reason;
  };
  const std::vector<uint8_t> good = TraceBuilder().Begin().End(0, 0).bytes();
  std::vector<Case> cases;
  cases.push_back({{}, "offset 0: empty file"});
  cases.push_back({{'V', 'P', 'T'}, "offset 0: truncated header"});
  cases.push_back({{'X', 'P', 'T'}, "offset 0: bad magic"});
  std::vector<uint8_t> magic = good;
  magic[7] = '2';
  cases.push_back({magic, "offset 0: bad magic"});
  cases.push_back({TraceBuilder(2).Begin().End(0, 0).bytes(),
                   "offset 8: unsupported version 2"});
  cases.push_back({TraceBuilder(0).Begin().End(0, 0).bytes(),
                   "offset 8: unsupported version 0"});
  std::vector<uint8_t> reserved = good;
  reserved[12] = 1;
  cases.push_back({reserved, "offset 12: nonzero reserved field"});
  cases.push_back({TraceBuilder().bytes(), "offset 16: no end block"});
  cases.push_back(
      {TraceBuilder().End(0, 0).bytes(), "offset 16: first block has type 2"});
  cases.push_back({TraceBuilder().Begin().Begin().End(0, 0).bytes(),
                   "a second begin block"});
  cases.push_back({TraceBuilder().Begin().End(0, 0).End(0, 0).bytes(),
                   "data after the end block"});
  cases.push_back(
      {TraceBuilder().Begin().End(5, 0).bytes(), "end block counts 5 calls"});
  cases.push_back({TraceBuilder().Begin().Block(9, {}).End(1, 0).bytes(),
                   "unknown block type 9"});
  cases.push_back({TraceBuilder().Begin().Block(1000, {}).End(1, 0).bytes(),
                   "unknown block type 1000"});
  std::vector<uint8_t> api;
  TraceBuilder::U32(api, 99);
  TraceBuilder::U32(api, 0);
  cases.push_back(
      {TraceBuilder().Block(1, api).End(0, 0).bytes(), "API version 99"});
  for (const Case& c : cases) {
    Trace trace;
    Status s = Parse(c.bytes, &trace);
    ASSERT_FALSE(s.ok()) << c.reason;
    EXPECT_NE(s.message().find(c.reason), std::string::npos) << s.message();
  }
  Trace trace;
  EXPECT_TRUE(Parse(good, &trace).ok());
}

// Counts that would need more memory than the file holds are rejected from
// the lengths alone, before anything is allocated.
TEST(TraceReaderHeaderTest, RejectsAbsurdCountsBeforeAllocating) {
  struct Case {
    std::vector<uint8_t> bytes;
    const char* reason;
  };
  std::vector<Case> cases;
  cases.push_back(
      {TraceBuilder()
           .Begin()
           .RawBlock(uint32_t(CallId::kPushMatrix), uint64_t{1} << 62, {})
           .bytes(),
       "offset 44: block length 4611686018427387904 beyond the end of the "
       "file"});
  cases.push_back(
      {TraceBuilder()
           .Begin()
           .RawBlock(uint32_t(CallId::kPushMatrix), ~uint64_t{0}, {})
           .bytes(),
       "beyond the end of the file"});
  {  // A section claiming 2^60 bytes inside a small block.
    std::vector<uint8_t> p;
    TraceBuilder::U32(p, VP_ARRAY_BUFFER);
    TraceBuilder::U64(p, uint64_t{1} << 60);
    TraceBuilder::Pointer(p, PointerKind::kClient, 0);
    TraceBuilder::U32(p, VP_STATIC_DRAW);
    TraceBuilder::Section(p, trace::Section::kData, uint64_t{1} << 60,
                          {1, 2, 3});
    cases.push_back({TraceBuilder()
                         .Begin()
                         .Block(uint32_t(CallId::kBufferData), p)
                         .End(1, 0)
                         .bytes(),
                     "vpBufferData: section of 1152921504606846976 bytes "
                     "beyond the block's 3"});
  }
  {  // vpDeleteBuffers of 2^30 names with 4 bytes of names.
    std::vector<uint8_t> p;
    TraceBuilder::U32(p, 1u << 30);
    TraceBuilder::Pointer(p, PointerKind::kClient, 0);
    TraceBuilder::Section(p, trace::Section::kData, 4, {1, 0, 0, 0});
    cases.push_back({TraceBuilder()
                         .Begin()
                         .Block(uint32_t(CallId::kDeleteBuffers), p)
                         .End(1, 0)
                         .bytes(),
                     "vpDeleteBuffers: needs 1073741824 names"});
  }
  {  // Client vertices with an index beyond them.
    std::vector<uint8_t> p;
    TraceBuilder::U32(p, VP_TRIANGLES);
    TraceBuilder::U32(p, 3);
    TraceBuilder::U32(p, VP_UNSIGNED_BYTE);
    TraceBuilder::Pointer(p, PointerKind::kClient, 0);
    TraceBuilder::Section(p, trace::Section::kIndices, 3, {0, 1, 200});
    TraceBuilder::Section(p, trace::Section::kVertices, 36,
                          std::vector<uint8_t>(36));
    cases.push_back(
        {TraceBuilder()
             .Begin()
             .Block(uint32_t(CallId::kDrawElements), p)
             .End(1, 0)
             .bytes(),
         "vpDrawElements: index 200 beyond the 3 recorded vertices"});
  }
  {  // A short payload.
    cases.push_back({TraceBuilder()
                         .Begin()
                         .Block(uint32_t(CallId::kViewport), {1, 2, 3})
                         .End(1, 0)
                         .bytes(),
                     "vpViewport: payload of 3 bytes, its fields need 16"});
  }
  {  // A section the call does not take.
    std::vector<uint8_t> p;
    TraceBuilder::U32(p, VP_MODELVIEW);
    TraceBuilder::Section(p, trace::Section::kData, 0, {});
    cases.push_back({TraceBuilder()
                         .Begin()
                         .Block(uint32_t(CallId::kMatrixMode), p)
                         .End(1, 0)
                         .bytes(),
                     "vpMatrixMode: section tag 1 not taken"});
  }
  for (const Case& c : cases) {
    Trace trace;
    Status s = Parse(c.bytes, &trace);
    ASSERT_FALSE(s.ok()) << c.reason;
    EXPECT_NE(s.message().find(c.reason), std::string::npos) << s.message();
  }
}

TEST(TraceReaderFileTest, MissingFileNamesThePath) {
  Trace trace;
  Status s = ReadTrace("/nonexistent/t.vpt", &trace);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/t.vpt: cannot open"),
            std::string::npos);
}

}  // namespace
}  // namespace vpsim
