// render_gpu/spirv_tool.cpp — build-time helper: `spirv_tool [--no-contraction] [--rte] IN.spv OUT.h SYMBOL`.
//
// With --no-contraction it decorates the result of every floating-point arithmetic instruction NoContraction, which
// SPIR-V defines as: not fused with another operation (no FMA) and not reassociated. glslang's `precise` covers only
// what feeds a precise variable; this covers everything, so strict kernels cannot drift from the CPU's evaluation.
// With --rte it declares `OpExecutionMode %main RoundingModeRTE 32` on every entry point, with `OpCapability
// RoundingModeRTE` and `OpExtension "SPV_KHR_float_controls"` (the capability needs the extension below SPIR-V 1.4;
// glslang --target-env vulkan1.1 writes 1.3). Without it the Vulkan spec leaves the rounding direction of OpFAdd, OpFMul
// and the rest to the implementation; with it, float32 results round to nearest even, as on the CPU.
// Then it writes the words as a C++ array for embedding in the binary.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace {

constexpr std::uint32_t kMagic = 0x07230203u;
constexpr std::uint32_t kOpDecorate = 71;
constexpr std::uint32_t kDecorationNoContraction = 42;
constexpr std::uint32_t kOpExtension = 10;
constexpr std::uint32_t kOpExtInstImport = 11;
constexpr std::uint32_t kOpMemoryModel = 14;
constexpr std::uint32_t kOpEntryPoint = 15;
constexpr std::uint32_t kOpExecutionMode = 16;
constexpr std::uint32_t kOpCapability = 17;
constexpr std::uint32_t kOpExecutionModeId = 331;
constexpr std::uint32_t kCapabilityRoundingModeRTE = 4467;
constexpr std::uint32_t kExecutionModeRoundingModeRTE = 4462;
constexpr std::uint32_t kFirstTypeOp = 19;  // OpTypeVoid
constexpr std::uint32_t kLastTypeOp = 39;   // OpTypeForwardPointer

bool isFloatArithmetic(std::uint32_t op) {
  switch (op) {
    case 127:  // OpFNegate
    case 129:  // OpFAdd
    case 131:  // OpFSub
    case 133:  // OpFMul
    case 136:  // OpFDiv
    case 140:  // OpFRem
    case 141:  // OpFMod
    case 142:  // OpVectorTimesScalar
    case 143:  // OpMatrixTimesScalar
    case 144:  // OpVectorTimesMatrix
    case 145:  // OpMatrixTimesVector
    case 146:  // OpMatrixTimesMatrix
    case 148:  // OpDot
      return true;
    default:
      return false;
  }
}

// A SPIR-V literal string: UTF-8 bytes, NUL-terminated, zero-padded to whole words, little-endian within each word.
std::vector<std::uint32_t> literalString(const std::string& text) {
  std::vector<std::uint32_t> out(text.size() / 4 + 1, 0u);
  for (std::size_t i = 0; i < text.size(); ++i) out[i / 4] |= std::uint32_t(std::uint8_t(text[i])) << (8 * (i % 4));
  return out;
}

std::string readString(const std::vector<std::uint32_t>& words, std::size_t from, std::size_t end) {
  std::string s;
  for (std::size_t i = from; i < end; ++i) {
    for (int b = 0; b < 4; ++b) {
      const char c = char((words[i] >> (8 * b)) & 0xffu);
      if (c == 0) return s;
      s += c;
    }
  }
  return s;
}

int fail(const std::string& message) {
  std::fprintf(stderr, "spirv_tool: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  bool noContraction = false, rte = false;
  int arg = 1;
  for (; arg < argc; ++arg) {
    const std::string flag = argv[arg];
    if (flag == "--no-contraction") {
      noContraction = true;
    } else if (flag == "--rte") {
      rte = true;
    } else {
      break;
    }
  }
  if (argc - arg != 3) return fail("usage: spirv_tool [--no-contraction] [--rte] IN.spv OUT.h SYMBOL");
  const std::string in = argv[arg], out = argv[arg + 1], symbol = argv[arg + 2];

  std::ifstream file(in, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (bytes.size() < 20 || bytes.size() % 4 != 0) return fail(in + ": not a SPIR-V module");
  std::vector<std::uint32_t> words(bytes.size() / 4);
  for (std::size_t i = 0; i < words.size(); ++i) {
    words[i] = std::uint32_t(std::uint8_t(bytes[4 * i])) | std::uint32_t(std::uint8_t(bytes[4 * i + 1])) << 8 |
               std::uint32_t(std::uint8_t(bytes[4 * i + 2])) << 16 | std::uint32_t(std::uint8_t(bytes[4 * i + 3])) << 24;
  }
  if (words[0] != kMagic) return fail(in + ": bad SPIR-V magic");

  std::size_t decorated = 0;
  if (noContraction) {
    std::set<std::uint32_t> already, targets;
    std::size_t firstType = 0;
    for (std::size_t at = 5; at < words.size();) {
      const std::uint32_t count = words[at] >> 16, op = words[at] & 0xffffu;
      if (count == 0 || at + count > words.size()) return fail(in + ": malformed instruction stream");
      if (op == kOpDecorate && count >= 3 && words[at + 2] == kDecorationNoContraction) already.insert(words[at + 1]);
      if (firstType == 0 && op >= kFirstTypeOp && op <= kLastTypeOp) firstType = at;
      if (isFloatArithmetic(op) && count >= 3) targets.insert(words[at + 2]);
      at += count;
    }
    if (firstType == 0) return fail(in + ": no type declarations");
    std::vector<std::uint32_t> decorations;
    for (std::uint32_t id : targets) {
      if (already.count(id)) continue;
      decorations.insert(decorations.end(), {(3u << 16) | kOpDecorate, id, kDecorationNoContraction});
      ++decorated;
    }
    // Annotations must precede the type declarations; inserting right before the first type keeps the layout valid.
    words.insert(words.begin() + static_cast<std::ptrdiff_t>(firstType), decorations.begin(), decorations.end());
  }

  std::size_t entryPoints = 0;
  if (rte) {
    // Logical layout (SPIR-V 2.4): capabilities, extensions, imports, memory model, entry points, execution modes,
    // then the rest. Find where each new instruction belongs, then insert from the back so earlier offsets hold.
    bool hasCapability = false, hasExtension = false;
    std::set<std::uint32_t> entries, declared;
    std::size_t afterCapabilities = 0, afterExtensions = 0, afterModes = 0;
    for (std::size_t at = 5; at < words.size();) {
      const std::uint32_t count = words[at] >> 16, op = words[at] & 0xffffu;
      if (count == 0 || at + count > words.size()) return fail(in + ": malformed instruction stream");
      if (op == kOpCapability && count == 2) {
        if (words[at + 1] == kCapabilityRoundingModeRTE) hasCapability = true;
        afterCapabilities = at + count;
      }
      if (op == kOpExtension) {
        if (readString(words, at + 1, at + count) == "SPV_KHR_float_controls") hasExtension = true;
        afterExtensions = at + count;
      }
      if (op == kOpEntryPoint && count >= 4) {
        entries.insert(words[at + 2]);
        afterModes = at + count;
      }
      if (op == kOpExecutionMode || op == kOpExecutionModeId) {
        if (op == kOpExecutionMode && count >= 3 && words[at + 2] == kExecutionModeRoundingModeRTE) declared.insert(words[at + 1]);
        afterModes = at + count;
      }
      if (op == kOpExtInstImport || op == kOpMemoryModel) {
        if (afterExtensions == 0) afterExtensions = at;  // no extensions yet: the new one goes before the imports
      }
      at += count;
    }
    if (afterCapabilities == 0 || afterModes == 0) return fail(in + ": no capabilities or no entry point");
    if (afterExtensions < afterCapabilities) afterExtensions = afterCapabilities;
    std::vector<std::uint32_t> modes;
    for (std::uint32_t id : entries) {
      if (declared.count(id)) continue;
      modes.insert(modes.end(), {(4u << 16) | kOpExecutionMode, id, kExecutionModeRoundingModeRTE, 32u});
    }
    entryPoints = entries.size();
    words.insert(words.begin() + static_cast<std::ptrdiff_t>(afterModes), modes.begin(), modes.end());
    if (!hasExtension) {
      std::vector<std::uint32_t> ext = literalString("SPV_KHR_float_controls");
      ext.insert(ext.begin(), (std::uint32_t(ext.size() + 1) << 16) | kOpExtension);
      words.insert(words.begin() + static_cast<std::ptrdiff_t>(afterExtensions), ext.begin(), ext.end());
    }
    if (!hasCapability) {
      const std::uint32_t cap[2] = {(2u << 16) | kOpCapability, kCapabilityRoundingModeRTE};
      words.insert(words.begin() + static_cast<std::ptrdiff_t>(afterCapabilities), cap, cap + 2);
    }
  }

  std::ofstream header(out);
  header << "// Generated by spirv_tool from " << in << (noContraction ? " (every float op NoContraction)" : "")
         << (rte ? " (RoundingModeRTE 32)" : "")
         << ". Do not edit.\n#pragma once\n#include <cstdint>\ninline constexpr std::uint32_t " << symbol << "[] = {";
  for (std::size_t i = 0; i < words.size(); ++i) header << (i % 8 == 0 ? "\n    " : " ") << words[i] << "u,";
  header << "\n};\n";
  // The module itself too, so spirv-val can check it.
  std::ofstream spv(out + ".spv", std::ios::binary);
  for (std::uint32_t w : words) {
    const char b[4] = {char(w & 0xffu), char((w >> 8) & 0xffu), char((w >> 16) & 0xffu), char(w >> 24)};
    spv.write(b, 4);
  }
  if (!header || !spv) return fail(out + ": cannot write");
  std::printf("spirv_tool: %s: %zu words, %zu instructions marked NoContraction, %zu entry points RoundingModeRTE\n",
              symbol.c_str(), words.size(), decorated, entryPoints);
  return 0;
}
