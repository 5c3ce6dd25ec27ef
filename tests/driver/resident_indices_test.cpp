// Static index buffers resident on the chip (kIndexBuffer, kDrawResident):
// uploaded once, drawn from local memory, validated, and the same output as
// indices sent with the draw.
#include <gtest/gtest.h>

#include "chip_model/chip.h"
#include "driver/stream_encoder.h"

namespace vpsim {
namespace {

constexpr double kIdentity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
const int32_t kX[4] = {-100, 100, 0, 50};
const int32_t kY[4] = {-100, -100, 100, 20};
const int32_t kZ[4] = {0, 0, 0, 0};

void Prologue(StreamEncoder* e) {
  e->Begin();
  e->SetTransform(kIdentity);
  e->SetViewport(0, 0, 64, 64, 0, 1);
  e->VertexBlockFixed(10, 4, kX, kY, kZ);
}

TEST(ResidentIndices, SameOutputAsSentIndicesAndNoIndexBytesLater) {
  const uint32_t indices[6] = {10, 11, 12, 11, 13, 12};  // vertex_base 10
  StreamEncoder sent;
  Prologue(&sent);
  const uint32_t relative[6] = {0, 1, 2, 1, 3, 2};
  sent.IndexBlock(2, 0, 6, relative);
  sent.Draw(4, 6);
  sent.EndFrame();
  Chip a{ChipConfig()};
  ASSERT_TRUE(a.Execute(sent.bytes().data(), sent.bytes().size()).ok());

  StreamEncoder resident;
  Prologue(&resident);
  resident.IndexBuffer(5, 4, 0, 6, indices);
  resident.DrawResident(4, 5, 0, 6, 10);
  resident.EndFrame();
  Chip b{ChipConfig()};
  ASSERT_TRUE(b.Execute(resident.bytes().data(), resident.bytes().size()).ok());
  EXPECT_EQ(a.last_frame_output().x, b.last_frame_output().x);
  EXPECT_EQ(a.last_frame_output().y, b.last_frame_output().y);
  const std::vector<uint32_t>* held = b.ResidentIndices(5);
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(std::vector<uint32_t>(indices, indices + 6), *held);
  ASSERT_EQ(b.last_frame_output().draws.size(), 1u);
  EXPECT_EQ(b.last_frame_output().draws[0].index_buffer, 5u);
  EXPECT_EQ(b.last_frame_output().draws[0].index_base, 10u);

  // The next frame draws from local memory: no index bytes cross the bus.
  StreamEncoder again;
  Prologue(&again);
  again.DrawResident(4, 5, 3, 3, 10);
  again.EndFrame();
  ASSERT_TRUE(b.Execute(again.bytes().data(), again.bytes().size()).ok());
  double index_bytes = -1, uploads = -1, read = -1, held_bytes = -1;
  for (const StatValue& row : b.last_frame_stats()) {
    if (row.group == "bus" && row.name == "index_bytes") index_bytes = row.value;
    if (row.name == "index_buffer_uploads") uploads = row.value;
    if (row.name == "resident_indices_read") read = row.value;
    if (row.name == "resident_index_bytes") held_bytes = row.value;
  }
  EXPECT_EQ(index_bytes, 0);
  EXPECT_EQ(uploads, 0);
  EXPECT_EQ(read, 3);
  EXPECT_EQ(held_bytes, 16);  // id, count, base and one word of 6 x 4 bits
}

TEST(ResidentIndices, BadReferencesAreErrorsNamingTheOffset) {
  const uint32_t indices[3] = {0, 1, 9};
  {
    StreamEncoder e;
    Prologue(&e);
    e.DrawResident(4, 3, 0, 3, 0);  // never uploaded
    Chip chip{ChipConfig()};
    const Status s = chip.Execute(e.bytes().data(), e.bytes().size());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("which the chip does not hold"), std::string::npos)
        << s.message();
    EXPECT_EQ(s.message().rfind("stream offset ", 0), 0u);
  }
  {
    StreamEncoder e;
    Prologue(&e);
    e.IndexBuffer(3, 4, 0, 3, indices);
    e.DrawResident(4, 3, 0, 3, 0);  // index 9 is not among the 4 vertices
    Chip chip{ChipConfig()};
    const Status s = chip.Execute(e.bytes().data(), e.bytes().size());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("resident index 9 outside"), std::string::npos)
        << s.message();
  }
  {
    StreamEncoder e;
    Prologue(&e);
    e.IndexBuffer(3, 4, 0, 3, indices);
    e.DrawResident(4, 3, 2, 3, 0);  // [2, 5) beyond 3 indices
    Chip chip{ChipConfig()};
    const Status s = chip.Execute(e.bytes().data(), e.bytes().size());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("beyond index buffer 3"), std::string::npos)
        << s.message();
  }
}

}  // namespace
}  // namespace vpsim
