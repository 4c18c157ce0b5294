// SPDX-License-Identifier: MIT
// The command line under hostile conditions: NaN/negative inputs (one warning with the counts),
// --max-memory, an output that is the input under another name (hard link, symbolic link, a
// redirection of "-"), a missing folder, an unwritable place and a full disk (RLIMIT_FSIZE via
// the shell's ulimit): status 1 or 2, one clear line, no partial file.

#include <gtest/gtest.h>

#include <set>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::run_tool;

std::size_t lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

std::filesystem::path write_ramp(const std::filesystem::path& path, int width, int height, bool invalid) {
    Image img(width, height);
    float v = 0.01f;
    for (float& x : img.values()) x = (v *= 1.01f);
    if (invalid) {
        img.values()[0] = std::numeric_limits<float>::quiet_NaN();
        img.values()[1] = std::numeric_limits<float>::infinity();
        img.values()[2] = -2.0f;
    }
    // The PFM writer itself (encode_image and write_image would write NaN and Inf as 0).
    struct Sink final : ByteSink {
        std::string bytes;
        void write(std::span<const unsigned char> b) override { bytes.append(b.begin(), b.end()); }
    } sink;
    find_format("pfm")->write(img, {}, sink);
    test::write_bytes(path, sink.bytes);
    return path;
}

TEST(HardeningCli, InvalidInputValuesGiveOneWarningAndFiniteOutput) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 8, 8, true);
    ASSERT_TRUE(std::isnan(read_image(in).image.values()[0]));
    for (const std::string op : {"reinhard02", "clamp", "mantiuk08"}) {
        SCOPED_TRACE(op);
        const auto out = tmp / (op + ".pfm");
        auto r = run_tool("hdrtone", {op, in.string(), out.string(), "--hdr-output"});
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err, "hdrtone " + op + ": warning: " + in.string() +
                             ": 2 NaN or infinite and 1 negative input values were treated as 0\n");
        const Image result = read_image(out).image;  // a range-for over a temporary's span dangles
        for (float v : result.values()) ASSERT_TRUE(std::isfinite(v));
    }
    // convert keeps values, but no NaN or Inf reaches a file.
    auto r = run_tool("hdrtone", {"convert", in.string(), (tmp / "c.pfm").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "hdrtone convert: warning: " + (tmp / "c.pfm").string() +
                         ": 2 NaN or infinite values were written as 0\n");
    const Image converted = read_image(tmp / "c.pfm").image;
    for (float v : converted.values()) ASSERT_TRUE(std::isfinite(v));
}

TEST(HardeningCli, MaxMemoryRefusesBeforeAllocating) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 64, 64, false);
    for (const std::vector<std::string>& cmd : {std::vector<std::string>{"convert"}, {"reinhard02"}}) {
        auto r = run_tool("hdrtone", {cmd[0], in.string(), (tmp / "out.bmp").string(), "--max-memory", "100K"});
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_EQ(lines(r.err), 1u) << r.err;
        EXPECT_NE(r.err.find(in.string() + ":2 (byte 3): image size 64x64 needs about"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("more than the memory limit of 100.0 KiB"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(tmp / "out.bmp"));
    }
    auto ok = run_tool("hdrtone", {"reinhard02", in.string(), (tmp / "out.bmp").string(), "--max-memory=1G"});
    EXPECT_EQ(ok.status, 0) << ok.err;
    for (const std::string bad : {"0", "12X", "-5", "1.5G", ""}) {
        auto r = run_tool("hdrtone", {"convert", in.string(), (tmp / "x.bmp").string(), "--max-memory=" + bad});
        EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
        EXPECT_NE(r.err.find("max-memory"), std::string::npos) << r.err;
    }
}

TEST(HardeningCli, RefusesOutputThatIsTheInputUnderAnotherName) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 4, 4, false);
    const std::string before = test::read_bytes(in);
    std::filesystem::create_hard_link(in, tmp / "hard.pfm");
    std::filesystem::create_symlink(in, tmp / "soft.pfm");
    for (const std::string out : {"hard.pfm", "soft.pfm", "./in.pfm"}) {
        SCOPED_TRACE(out);
        const std::string target = out == "./in.pfm" ? (tmp.path() / "." / "in.pfm").string() : (tmp / out).string();
        auto r = run_tool("hdrtone", {"convert", in.string(), target});
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_NE(r.err.find("is the input file; refusing to overwrite it (use --force)"), std::string::npos) << r.err;
        EXPECT_EQ(test::read_bytes(in), before);
    }
    // "-" as the input, with stdin redirected from the output file.
    auto r = run_tool("hdrtone", {"convert", "-", in.string()}, in.string());
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("(through a redirection)"), std::string::npos) << r.err;
    // --force allows it; the write is atomic, so the hard link gets a new file.
    auto forced = run_tool("hdrtone", {"convert", in.string(), (tmp / "hard.pfm").string(), "--force"});
    EXPECT_EQ(forced.status, 0) << forced.err;
}

TEST(HardeningCli, MissingFolderAndUnwritablePlaceGiveOneLine) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 4, 4, false);
    for (const std::string& out : {(tmp / "no" / "such" / "out.bmp").string(), std::string("/proc/out.bmp")}) {
        SCOPED_TRACE(out);
        auto r = run_tool("hdrtone", {"reinhard02", in.string(), out});
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_EQ(lines(r.err), 1u) << r.err;
        EXPECT_EQ(r.err.find("hdrtone reinhard02: " + out + ": cannot create the output file: "), 0u) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
    EXPECT_FALSE(std::filesystem::exists(tmp / "no"));
}

TEST(HardeningCli, FullDiskLeavesNoPartialFile) {
    // ulimit -f 8 (blocks of 512 bytes) makes writes past 4 KiB fail with EFBIG, as a full disk
    // would fail with ENOSPC; SIGXFSZ is ignored so that write() returns the error.
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 32, 32, false);  // 12 KiB of floats
    const auto out = tmp / "out.pfm";
    const auto err = tmp / "err.txt";
    const std::string cmd = "trap '' XFSZ; ulimit -f 8; exec '" + (test::bin_dir() / "hdrtone").string() +
                            "' convert '" + in.string() + "' '" + out.string() + "' 2>'" + err.string() + "'";
    const int raw = std::system(cmd.c_str());  // /bin/sh -c
    ASSERT_TRUE(WIFEXITED(raw));
    EXPECT_EQ(WEXITSTATUS(raw), 1);
    const std::string message = test::read_bytes(err);
    EXPECT_EQ(lines(message), 1u) << message;
    EXPECT_EQ(message.find("hdrtone convert: " + out.string() + ": cannot write the output file: "), 0u) << message;
    EXPECT_FALSE(std::filesystem::exists(out));
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(tmp.path())) ++files;
    EXPECT_EQ(files, 2u);  // in.pfm and err.txt: no temporary file left
}

// Temporary files have one short name whatever OUT's ('.hdrtone-XXXXXXXX.tmp'), so an OUT
// name of 250 bytes (NAME_MAX is 255) can be written.
TEST(HardeningCli, LongOutputNameIsWritten) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 4, 4, false);
    const std::string name = std::string(246, 'n') + ".pfm";
    ASSERT_EQ(name.size(), 250u);
    auto r = run_tool("hdrtone", {"convert", in.string(), (tmp / name).string()});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::is_regular_file(tmp / name));
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(tmp.path())) ++files;
    EXPECT_EQ(files, 2u);
}

// A name with a newline or an escape sequence is quoted: the error stays one line and no
// control character reaches the terminal.
TEST(HardeningCli, NamesWithControlCharactersAreQuoted) {
    test::TempDir tmp;
    const std::string name = (tmp / "a\nb\x1b[31m.ppm").string();
    auto r = run_tool("hdrtone", {"convert", name, (tmp / "out.pfm").string()});
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("a\\nb\\x1b[31m.ppm\": cannot open"), std::string::npos) << r.err;
    EXPECT_EQ(quote_name("plain name.ppm"), "plain name.ppm");
    EXPECT_EQ(quote_name("q\"\t\\.ppm\x7f"), "\"q\\\"\\t\\\\.ppm\\x7f\"");
}

std::size_t temporaries(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        n += name.starts_with(".hdrtone-") && name.ends_with(".tmp");
    }
    return n;
}

// A FIFO and a character device are written through (no temporary file, no rename): they stay
// what they are, and the FIFO's reader gets the whole file.
TEST(HardeningCli, FifoAndDeviceOutputsAreWrittenThrough) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 16, 16, false);
    // Tests run as root, where a regression would replace /dev/null and /dev/stdout themselves:
    // a device node of our own first (mknod needs root; elsewhere /dev/null is safe anyway).
    const auto device = tmp / "null.ppm";
    if (::mknod(device.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) == 0) {
        auto d = run_tool("hdrtone", {"clamp", in.string(), device.string()});
        EXPECT_EQ(d.status, 0) << d.err;
        ASSERT_TRUE(std::filesystem::is_character_file(device)) << "would have replaced /dev/null";
        std::filesystem::remove(device);
    }
    auto r = run_tool("hdrtone", {"clamp", in.string(), "/dev/null", "--format", "ppm"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
    // /dev/stdout when stdout is a pipe (/proc/self/fd/1 names "pipe:[...]", not a path).
    const std::string piped = "'" + (test::bin_dir() / "hdrtone").string() + "' convert '" + in.string() +
                              "' /dev/stdout --format pfm | cat >'" + (tmp / "piped.pfm").string() + "'";
    EXPECT_EQ(std::system(piped.c_str()), 0);
    EXPECT_TRUE(test::read_bytes(tmp / "piped.pfm") == test::read_bytes(in));
    // /dev/stdout appended to a file (>>): written into the open file, not replacing it.
    test::write_bytes(tmp / "piped.pfm", "kept\n");
    const std::string appended = "'" + (test::bin_dir() / "hdrtone").string() + "' convert '" + in.string() +
                                 "' /dev/stdout --format pfm >>'" + (tmp / "piped.pfm").string() + "'";
    EXPECT_EQ(std::system(appended.c_str()), 0);
    EXPECT_TRUE(test::read_bytes(tmp / "piped.pfm") == "kept\n" + test::read_bytes(in));
    std::filesystem::remove(tmp / "piped.pfm");

    const auto fifo = tmp / "out.pfm";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // Our own write end keeps the reader from blocking forever (and from seeing end of file
    // before the tool opened the FIFO) if the tool wrote somewhere else.
    const int rfd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(rfd, 0);
    const int wfd = ::open(fifo.c_str(), O_WRONLY);
    ASSERT_GE(wfd, 0);
    ::fcntl(rfd, F_SETFL, ::fcntl(rfd, F_GETFL) & ~O_NONBLOCK);
    std::string received;
    std::thread reader([&] {
        char block[4096];
        for (ssize_t n; (n = ::read(rfd, block, sizeof block)) > 0;) received.append(block, n);
    });
    r = run_tool("hdrtone", {"convert", in.string(), fifo.string()});
    ::close(wfd);
    reader.join();
    ::close(rfd);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::is_fifo(fifo));
    EXPECT_TRUE(received == test::read_bytes(in)) << received.size() << " bytes received";
    EXPECT_EQ(temporaries(tmp.path()), 0u);
}

// A symbolic link is followed: its target is replaced atomically and the link stays a link.
// A replaced file keeps its permission bits.
TEST(HardeningCli, SymlinkIsFollowedAndPermissionsAreKept) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 4, 4, false);
    std::filesystem::create_directory(tmp / "real");
    test::write_bytes(tmp / "real" / "target.pfm", "old");
    std::filesystem::create_symlink("real/target.pfm", tmp / "link.pfm");
    auto r = run_tool("hdrtone", {"convert", in.string(), (tmp / "link.pfm").string()});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::is_symlink(tmp / "link.pfm"));
    EXPECT_EQ(test::read_bytes(tmp / "real" / "target.pfm"), test::read_bytes(in));
    EXPECT_EQ(temporaries(tmp / "real"), 0u);
    EXPECT_EQ(temporaries(tmp.path()), 0u);

    using std::filesystem::perms;
    const auto out = tmp / "private.pfm";
    test::write_bytes(out, "old");
    std::filesystem::permissions(out, perms::owner_read | perms::owner_write);
    r = run_tool("hdrtone", {"convert", in.string(), out.string()});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(std::filesystem::status(out).permissions(), perms::owner_read | perms::owner_write);
    EXPECT_EQ(test::read_bytes(out), test::read_bytes(in));
}

// Past `ulimit -f`, without the shell ignoring SIGXFSZ: the tool ignores it itself, so the
// write fails with EFBIG and the usual one-line error names OUT (status 1, not 128 + 25).
TEST(HardeningCli, FileSizeLimitIsAWriteError) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 32, 32, false);
    const auto out = tmp / "out.pfm";
    const auto err = tmp / "err.txt";
    const std::string cmd = "ulimit -f 8; exec '" + (test::bin_dir() / "hdrtone").string() + "' convert '" +
                            in.string() + "' '" + out.string() + "' 2>'" + err.string() + "'";
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw)) << "killed by signal " << WTERMSIG(raw);
    EXPECT_EQ(WEXITSTATUS(raw), 1);
    const std::string message = test::read_bytes(err);
    EXPECT_EQ(message.find("hdrtone convert: " + out.string() + ": cannot write the output file: "), 0u) << message;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(temporaries(tmp.path()), 0u);
}

// SIGTERM while the output is being written: the temporary file is removed and the process
// dies of the signal. The test waits until the temporary file exists, then sends the signal.
TEST(HardeningCli, SigtermRemovesTheTemporaryFile) {
    test::TempDir tmp;
    const auto in = write_ramp(tmp / "in.pfm", 1500, 1500, false);
    std::filesystem::create_directory(tmp / "out");
    const std::string tool = (test::bin_dir() / "hdrtone").string();
    const std::string out = (tmp / "out" / "out.png").string();
    const char* argv[] = {tool.c_str(), "convert", in.c_str(), out.c_str(), nullptr};
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, const_cast<char* const*>(argv), environ), 0);
    bool seen = false;
    int status = 0;
    for (int i = 0; i < 60000 && !seen; ++i) {
        if (::waitpid(pid, &status, WNOHANG) == pid) break;
        seen = temporaries(tmp / "out") > 0;
        if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ASSERT_TRUE(seen) << "the tool finished before its temporary file was seen";
    ::kill(pid, SIGTERM);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
    EXPECT_EQ(temporaries(tmp / "out"), 0u);
    EXPECT_FALSE(std::filesystem::exists(out));
}

// A pipe or a device is read up to the memory limit, then refused with a message naming it.
TEST(HardeningCli, EndlessInputsAreRefusedAtTheMemoryLimit) {
    for (const std::string in : {"/dev/zero", "-"}) {
        SCOPED_TRACE(in);
        auto r = run_tool("hdrtone", {"info", in, "--max-memory", "1M"}, in == "-" ? "/dev/zero" : "");
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_EQ(lines(r.err), 1u) << r.err;
        const std::string name = in == "-" ? "<stdin>" : in;
        EXPECT_EQ(r.err.find("hdrtone info: " + name + ": more than 1048576 bytes"), 0u) << r.err;
        EXPECT_NE(r.err.find("refusing"), std::string::npos) << r.err;
    }
}

// Running out of memory is reported with the file's name, not as a bare "out of memory".
TEST(HardeningCli, OutOfMemoryNamesTheFile) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "ulimit -v does not work with AddressSanitizer's shadow memory";
#else
    test::TempDir tmp;
    const auto err = tmp / "err.txt";
    const std::string cmd = "ulimit -v 400000; exec '" + (test::bin_dir() / "hdrtone").string() +
                            "' info - --max-memory 1000T </dev/zero 2>'" + err.string() + "'";
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw));
    EXPECT_EQ(WEXITSTATUS(raw), 1);
    const std::string message = test::read_bytes(err);
    EXPECT_EQ(lines(message), 1u) << message;
    EXPECT_EQ(message.find("hdrtone info: <stdin>: out of memory while reading"), 0u) << message;
#endif
}

TEST(HardeningCli, BombsAreRefusedBeforeAllocating) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "ulimit -v does not work with AddressSanitizer's shadow memory";
#else
    // With the pixel and memory limits out of the way, only the check of the declared size
    // against the bytes present stands between these files and a multi-GiB allocation; under
    // ulimit -v such an allocation would fail as "out of memory" instead.
    int bombs = 0;
    test::TempDir tmp;
    for (const auto& e : std::filesystem::recursive_directory_iterator(
             std::filesystem::path(HDRTONE_SOURCE_DIR) / "tests" / "corpus")) {
        const std::string name = e.path().filename().string();
        if (!e.is_regular_file() || name.find("bomb-") == std::string::npos)
            continue;
        SCOPED_TRACE(name);
        ++bombs;
        const auto err = tmp / "err.txt";
        const std::string cmd = "ulimit -v 400000; exec '" + (test::bin_dir() / "hdrtone").string() + "' convert '" +
                                e.path().string() + "' '" + (tmp / "out.pfm").string() +
                                "' --threads 1 --max-pixels 9000000000000000000 --max-memory 1000T 2>'" +
                                err.string() + "'";
        const int raw = std::system(cmd.c_str());
        ASSERT_TRUE(WIFEXITED(raw));
        const std::string message = test::read_bytes(err);
        EXPECT_EQ(WEXITSTATUS(raw), 1) << message;
        EXPECT_EQ(message.find("out of memory"), std::string::npos) << message;
        EXPECT_NE(message.find("(byte "), std::string::npos) << message;
    }
    EXPECT_GE(bombs, 8);
#endif
}

}  // namespace
}  // namespace hdrtone

namespace hdrtone::test {
namespace {

// With two bad samples far apart (different row chunks), the error names the first one at
// every run and thread count: the pool rethrows the lowest failing chunk's error.
TEST(HardeningCli, TwoBadSamplesGiveTheSameErrorInEveryRun) {
    TempDir tmp;
    const int w = 512, h = 512;
    // Binary PPM with colour resolution 100: bytes 200 are bad, at rows 40 and 480.
    std::string ppm = "P6\n" + std::to_string(w) + " " + std::to_string(h) + "\n100\n";
    std::string raster(static_cast<std::size_t>(3 * w * h), '\x10');
    raster[static_cast<std::size_t>(3 * (40 * w + 7))] = static_cast<char>(200);
    raster[static_cast<std::size_t>(3 * (480 * w + 300) + 2)] = static_cast<char>(201);
    write_bytes(tmp / "bad.ppm", ppm + raster);
    // 8-bit BMP with a 2-colour palette: indices 7 and 9 are beyond it, at rows 30 and 500.
    auto le = [](std::string& s, std::uint32_t v, int n) {
        for (int i = 0; i < n; ++i) s += static_cast<char>(v >> (8 * i));
    };
    std::string bmp = "BM";
    const std::uint32_t offset = 14 + 40 + 2 * 4;
    le(bmp, offset + w * h, 4);
    le(bmp, 0, 4);
    le(bmp, offset, 4);
    le(bmp, 40, 4);
    le(bmp, w, 4);
    le(bmp, static_cast<std::uint32_t>(-h), 4);  // top-down
    le(bmp, 1, 2);
    le(bmp, 8, 2);
    le(bmp, 0, 4);
    le(bmp, w * h, 4);
    le(bmp, 2835, 4);
    le(bmp, 2835, 4);
    le(bmp, 2, 4);
    le(bmp, 0, 4);
    bmp += std::string("\x00\x00\x00\x00\xff\xff\xff\x00", 8);
    std::string pixels(static_cast<std::size_t>(w * h), '\x01');
    pixels[static_cast<std::size_t>(30 * w + 5)] = 7;
    pixels[static_cast<std::size_t>(500 * w + 100)] = 9;
    write_bytes(tmp / "bad.bmp", bmp + pixels);
    for (const char* file : {"bad.ppm", "bad.bmp"}) {
        SCOPED_TRACE(file);
        std::set<std::string> messages;
        for (int run = 0; run < 20; ++run) {
            const RunResult r = run_tool("hdrtone", {"convert", (tmp / file).string(), (tmp / "out.pfm").string(),
                                                     "--threads", "2"});
            EXPECT_EQ(r.status, 1);
            messages.insert(r.err);
        }
        ASSERT_EQ(messages.size(), 1u) << *messages.begin() << *messages.rbegin();
        const std::string& m = *messages.begin();
        EXPECT_NE(m.find(std::string(file) == "bad.ppm" ? "(7, 40)" : "(5, 30)"), std::string::npos) << m;
        EXPECT_FALSE(std::filesystem::exists(tmp / "out.pfm"));
    }
}

}  // namespace
}  // namespace hdrtone::test
