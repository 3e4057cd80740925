// The name tables every choice is read from: unique names and values, parsing and errors that
// name the option and the valid names.

#include "trajex/core/choices.h"

#include <gtest/gtest.h>

#include <set>

#include "trajex/core/convolution.h"
#include "trajex/core/filter_modes.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/output_units.h"
#include "trajex/core/retarget.h"

namespace trajex::core {
namespace {

// Names and values unique, every name non-empty with help, and each value's values 0..n−1 so a
// value added to the enum without its row leaves a gap.
template <class E>
void expectWellFormed() {
  std::set<std::string_view> names;
  std::set<int> values;
  for (const auto& row : choiceRows<E>()) {
    EXPECT_FALSE(row.name.empty());
    EXPECT_FALSE(row.help.empty()) << row.name;
    EXPECT_TRUE(names.insert(row.name).second) << "twice: " << row.name;
    EXPECT_TRUE(values.insert(static_cast<int>(row.value)).second) << row.name;
    EXPECT_EQ(parseChoice<E>(row.name, "--x"), row.value);
    EXPECT_EQ(choiceName(row.value), row.name);
  }
  ASSERT_FALSE(values.empty());
  EXPECT_EQ(*values.rbegin(), static_cast<int>(values.size()) - 1);
}

TEST(Choices, TablesAreWellFormed) {
  expectWellFormed<FilterMode>();
  expectWellFormed<Boundary>();
  expectWellFormed<RetargetMethod>();
  expectWellFormed<io::Format>();
  expectWellFormed<io::WriterFormat>();
  expectWellFormed<OutputUnits>();
}

TEST(Choices, AnUnknownNameIsAnInputErrorNamingTheOptionAndTheChoices) {
  try {
    (void)parseChoice<Boundary>("wrap", "--boundary");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--boundary");
    EXPECT_EQ(std::string(e.what()),
              "--boundary: unknown boundary 'wrap'; expected reflect, hold, mirror or linear");
  }
  EXPECT_EQ(choiceList<RetargetMethod>(), "sync, velocity or naive");
}

TEST(Choices, FilterModesRunFromTheirRow) {
  Trajectories line(1, 50);
  for (int f = 0; f < 50; ++f) line.setPosition(0, f, Eigen::Vector3d(f, 2 * f, 0));
  FilterParams p;
  p.sigma = {2, SigmaUnit::Frames};
  // A straight line passes the cartoon filter unchanged (its LoG is zero-mean, reflect keeps it).
  const Trajectories c = filterTrajectories(line, FilterMode::Cartoon, p);
  EXPECT_LT((c.data() - line.data()).cwiseAbs().maxCoeff(), 1e-9);
  p.amount = 0.01;
  EXPECT_THROW(filterTrajectories(line, FilterMode::Seed, p), InputError);
}

TEST(Formats, ReadersAndWritersByExtension) {
  EXPECT_TRUE(io::isTakeFile("a/b/Walk.BVH"));
  EXPECT_TRUE(io::isTakeFile("02_01.amc"));
  EXPECT_FALSE(io::isTakeFile("02.asf"));
  EXPECT_EQ(io::takeFilePatterns(), "*.bvh *.amc");
  EXPECT_EQ(io::writerFor("x.BVH", io::OutputKind::Take, "-o").value, io::WriterFormat::Bvh);
  EXPECT_EQ(io::writerFor("x.glb", io::OutputKind::Take, "-o").value, io::WriterFormat::Glb);
  EXPECT_EQ(io::writerFor("x.GLTF", io::OutputKind::Take, "-o").value, io::WriterFormat::Gltf);
  EXPECT_THROW(io::writerFor("x.glb", io::OutputKind::Trajectories, "-o"), InputError);
  EXPECT_THROW(io::writerFor("x.fbx", io::OutputKind::Take, "-o"), InputError);
  EXPECT_THROW(io::writerFor("x.parquet", io::OutputKind::Trajectories, "-o"), InputError);
  EXPECT_EQ(io::writerFor("x.npy", io::OutputKind::Trajectories, "-o").value,
            io::WriterFormat::PositionsNpy);
  EXPECT_EQ(io::writerFor("x.MP4", io::OutputKind::Video, "-o").value, io::WriterFormat::Mp4);
  EXPECT_THROW(io::writerFor("noextension", io::OutputKind::Image, "-o"), InputError);
  try {
    (void)io::writerFor("x.fbx", io::OutputKind::Take, "--output");
    ADD_FAILURE() << "x.fbx was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--output: 'x.fbx': trajex writes this output as .bvh, .glb or .gltf, not as .fbx");
  }
}

}  // namespace
}  // namespace trajex::core
