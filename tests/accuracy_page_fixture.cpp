// tests/accuracy_page_fixture.cpp — writes the accuracy page of the made-up sweep (tests/accuracy_fixture.h) for the
// browser test: its answers are known, and its pictures are 854x480 (the size whose images overflowed the old page).
//   accuracy_page_fixture OUT.html
#include <cstdio>

#include "accuracy_fixture.h"
#include "replay/replay.h"
#include "tools/images.h"

namespace {

// A gradient with a grid of bright lines: a picture whose scaling the eye (and the screenshot) can judge.
rad::bench::Picture testPicture(const std::string& title, std::uint32_t w, std::uint32_t h, int shift) {
  rad::bench::Picture p{title, w, h, std::vector<std::uint8_t>(std::size_t{w} * h * 3)};
  for (std::uint32_t y = 0; y < h; ++y) {
    for (std::uint32_t x = 0; x < w; ++x) {
      const bool line = x % 64 == 0 || y % 64 == 0;
      std::uint8_t* px = &p.rgb[(std::size_t{y} * w + x) * 3];
      px[0] = line ? 255 : static_cast<std::uint8_t>((x * 255 / w + static_cast<std::uint32_t>(shift)) % 256);
      px[1] = line ? 255 : static_cast<std::uint8_t>(y * 255 / h);
      px[2] = line ? 255 : 96;
    }
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: accuracy_page_fixture OUT.html\n");
    return 2;
  }
  rad::bench::AccuracyReport r = rad::test::syntheticSweep();
  const char* titles[] = {"reference", "knee (cheapest invisible): steps 48", "steps 48 against the reference, difference x8",
                          "next cheaper (visible): steps 32", "steps 32 against the reference, difference x8"};
  std::vector<std::string> encoded;
  int shift = 0;
  for (const char* title : titles) {
    r.pictures.push_back(testPicture(title, 854, 480, shift += 40));
    const rad::bench::Picture& p = r.pictures.back();
    auto png = rad::images::encodePng(p.width, p.height, 3, p.rgb);
    if (!png) {
      std::fprintf(stderr, "%s\n", png.error().message.c_str());
      return 3;
    }
    encoded.push_back(rad::images::base64(*png));
  }
  const std::string page = rad::bench::accuracyHtml(r, encoded);
  auto written = rad::replay::writeFileAtomically(argv[1], std::vector<std::uint8_t>(page.begin(), page.end()));
  if (!written) {
    std::fprintf(stderr, "%s\n", written.error().message.c_str());
    return 3;
  }
  return 0;
}
