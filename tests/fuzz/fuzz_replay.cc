// The main of a fuzz target in the normal (GCC) build, where libFuzzer is not available: it
// runs the target on every file of the seed corpus, then on -runs=N deterministic mutations of
// them (the mutations that found the issue's crashes: numbers swapped for huge, tiny, negative,
// nan and infinite values, lines duplicated and deleted, long strings and control characters,
// bytes flipped, inserted and cut), so that ctest checks each reader quickly and always the
// same way. Long runs are libFuzzer's (scripts/fuzz).
//   fuzz_NAME [-runs=N] [-seed=S] CORPUS_DIR_OR_FILE...
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "util/random.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// SplitMix64 (util/random.h) as a generator: the same sequence on every platform.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    const std::uint64_t out = gaitlab::splitmix64(state_);
    state_ += 0x9E3779B97F4A7C15ULL;
    return out;
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }

 private:
  std::uint64_t state_;
};

const char* const kNumbers[] = {"1e308",
                                "-1e308",
                                "1.7976931348623157e308",
                                "nan",
                                "inf",
                                "-inf",
                                "1e-300",
                                "-1e-300",
                                "0",
                                "-0.0",
                                "1e-8",
                                "3.5e38",
                                "1e154",
                                "1e300",
                                "-1",
                                "99999999999999999999",
                                "4.9e-324",
                                "1e-45"};
const char* const kTexts[] = {"\x1b[31m",   "\n",          "\t",        "\r", "\x7f",
                              "\xff\xfe",   "\"",          "[",         "]",  "=",
                              "[[body]]\n", "[[joint]]\n", "[world]\n", "#",  "\\u0000"};

// Start and length of a number (digits, signs, '.', 'e') at or after `from`, or npos.
std::pair<std::size_t, std::size_t> number_at(const std::string& s, std::size_t from) {
  const auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  std::size_t i = from;
  while (i < s.size() && !is_digit(s[i])) ++i;
  if (i == s.size()) return {std::string::npos, 0};
  std::size_t start = i;
  if (start > 0 && (s[start - 1] == '-' || s[start - 1] == '+')) --start;
  while (i < s.size() && (is_digit(s[i]) || s[i] == '.' || s[i] == 'e' || s[i] == 'E' ||
                          ((s[i] == '-' || s[i] == '+') && (s[i - 1] == 'e' || s[i - 1] == 'E')))) {
    ++i;
  }
  return {start, i - start};
}

// The line [start, end) around position `at`.
std::pair<std::size_t, std::size_t> line_at(const std::string& s, std::size_t at) {
  const std::size_t start = at == 0 ? 0 : s.rfind('\n', at - 1) + 1;
  const std::size_t nl = s.find('\n', at);
  return {start, nl == std::string::npos ? s.size() : nl + 1};
}

void mutate(std::string& s, Random& r) {
  const std::size_t at = r.below(s.size() + 1);
  switch (r.below(9)) {
    case 0:
    case 1: {  // a number swapped for an extreme one (the commonest finding)
      const auto [start, length] = number_at(s, at);
      if (start == std::string::npos) break;
      s.replace(start, length, kNumbers[r.below(std::size(kNumbers))]);
      break;
    }
    case 2: {  // a line duplicated
      const auto [start, end] = line_at(s, at);
      s.insert(end, s.substr(start, end - start));
      break;
    }
    case 3: {  // a line deleted
      const auto [start, end] = line_at(s, at);
      s.erase(start, end - start);
      break;
    }
    case 4:  // a long run of one character inside whatever is there (a name, a key)
      s.insert(at, std::string(1 + r.below(5000), static_cast<char>('a' + r.below(26))));
      break;
    case 5:
      s.insert(at, kTexts[r.below(std::size(kTexts))]);
      break;
    case 6:
      if (at < s.size()) s[at] = static_cast<char>(r.next());
      break;
    case 7:
      s.erase(at, r.below(16));
      break;
    default:
      s.resize(at);
      break;
  }
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The input being run, written to fuzz-crash.input (in the working folder) when the target
// ends the process, so that a finding can be replayed and become a regression seed.
const std::string* running = nullptr;

extern "C" void save_running_input(int signal) {
  if (running != nullptr) {
    const int fd = ::open("fuzz-crash.input", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      [[maybe_unused]] const auto written = ::write(fd, running->data(), running->size());
      ::close(fd);
    }
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void run(const std::string& input) {
  running = &input;
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
  running = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 0;
  std::uint64_t seed = 1;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.starts_with("-runs=")) {
      runs = std::stol(arg.substr(6));
    } else if (arg.starts_with("-seed=")) {
      seed = std::stoull(arg.substr(6));
    } else if (fs::is_directory(arg)) {
      for (const auto& e : fs::directory_iterator(arg)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
    } else if (fs::is_regular_file(arg)) {
      files.emplace_back(arg);
    } else {
      std::fprintf(stderr, "%s: %s is not a file, a folder or -runs=N / -seed=S\n", argv[0],
                   arg.c_str());
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: %s [-runs=N] [-seed=S] CORPUS_DIR_OR_FILE...\n", argv[0]);
    return 2;
  }
  for (const int signal : {SIGABRT, SIGSEGV, SIGFPE, SIGILL, SIGBUS}) {
    std::signal(signal, save_running_input);
  }
  std::sort(files.begin(), files.end());  // the directory's order is the file system's
  std::vector<std::string> corpus;
  for (const fs::path& f : files) corpus.push_back(read(f));
  for (const std::string& input : corpus) run(input);
  Random random(seed);
  for (long i = 0; i < runs; ++i) {
    std::string input = corpus[static_cast<std::size_t>(i) % corpus.size()];
    const std::size_t mutations = 1 + random.below(4);
    for (std::size_t m = 0; m < mutations; ++m) mutate(input, random);
    run(input);
  }
  std::printf("%s: %zu seeds and %ld mutations, no finding\n", argv[0], corpus.size(), runs);
  return 0;
}
