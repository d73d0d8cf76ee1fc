#pragma once
// The binaries an FMU carries (binaries/<platform>/), read from their headers only: no code is
// loaded. PE (win32, win64): machine, DLL flag, export names. ELF (linux32, linux64): class,
// machine, the symbol versions it needs (.gnu.version_r), e.g. GLIBC_2.34 for pthread_once.
// Both readers treat the bytes as hostile: every offset is checked against the file.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flm::master {

/// What the headers of one binary say.
struct binary_image {
    enum class format { unknown, pe, elf };
    format kind = format::unknown;
    std::string problem;         ///< why the headers cannot be read (then kind is unknown)
    bool is_64bit = false;       ///< PE32+ or ELFCLASS64
    std::uint16_t machine = 0;   ///< PE: IMAGE_FILE_MACHINE_*; ELF: e_machine
    bool shared_library = false; ///< PE: IMAGE_FILE_DLL; ELF: ET_DYN
    /// PE: the names of the export table. ELF: the defined global functions of .dynsym.
    std::vector<std::string> exports;
    /// ELF: one entry per symbol version needed from a library (.gnu.version_r), with the
    /// undefined symbols of .dynsym bound to it, in file order.
    struct version_need {
        std::string library; ///< "libc.so.6"
        std::string version; ///< "GLIBC_2.14"
        std::vector<std::string> symbols;
    };
    std::vector<version_need> needs;
    bool has_version_table = false; ///< ELF: .gnu.version_r was found
};

/// Reads the headers of a PE or ELF file held in memory.
binary_image read_binary_image(std::string_view bytes);
/// Reads `file` (at most `max_bytes`) and its headers; a file that cannot be read is a problem.
binary_image read_binary_file(const std::filesystem::path& file,
                              std::uintmax_t max_bytes = std::uintmax_t{1} << 30);

/// "PE32+ AMD64 DLL", "ELF64 x86-64 shared object", "not a PE or ELF file (...)".
std::string describe(const binary_image& image);
/// The machine's name ("AMD64", "i386", "x86-64", "AArch64", ...) or "machine 0x1234".
std::string machine_name(const binary_image& image);

/// A glibc symbol version as (major, minor): "GLIBC_2.34" -> (2, 34), also "2.34"; nullopt for
/// other text ("GLIBC_PRIVATE", "GCC_3.0").
std::optional<std::pair<int, int>> glibc_version(std::string_view text);
/// The need of the newest GLIBC_x.y version the image needs ("GLIBC_2.34"), or nullptr.
const binary_image::version_need* newest_glibc(const binary_image& image);
/// Symbols needing a GLIBC version newer than `floor`, each as "name@GLIBC_x.y", in file order.
std::vector<std::string> symbols_above_glibc(const binary_image& image, std::pair<int, int> floor);

/// The FMI 2.0 platform folders and the file name of a model's binary in each ("<id>.dll" for
/// win32/win64, "<id>.so" for linux32/linux64, "<id>.dylib" for darwin32/darwin64); nullopt for a
/// folder that is not an FMI 2.0 platform.
std::optional<std::string> binary_file_name(std::string_view platform, std::string_view model_identifier);

/// FMI 3.0: whether `name` is a platform tuple <arch>-<sys>[-<abi>...] of the standard (arch aarch32,
/// aarch64, riscv32, riscv64, x86, x86_64, ppc32, ppc64; sys darwin, linux, windows).
bool is_fmi3_platform_tuple(std::string_view name);
/// FMI 3.0: the file name of a model's shared library in binaries/<arch>-<sys> ("<id>.dll" on
/// windows, "<id>.so" on linux, "<id>.dylib" on darwin); nullopt for other names (a tuple with an ABI
/// part, which may hold static libraries, a vendor's name, an FMI 2.0 platform name).
std::optional<std::string> fmi3_binary_file_name(std::string_view tuple, std::string_view model_identifier);

/// One folder under binaries/.
struct platform_binary {
    std::string platform;        ///< "linux64", "win64", "x86_64-linux", ... or an unknown folder name
    bool known_platform = false; ///< one of the FMI 2.0 platform names (FMI 3.0: an <arch>-<sys> tuple)
    std::filesystem::path file;  ///< the model's binary, when the folder holds it
    std::size_t other_files = 0; ///< files beside it (dependencies, or a misnamed binary)
};

/// The folders under `<fmu_root>/binaries`, sorted by name; empty when there is none. Only
/// regular files count (symbolic links are refused by the archive layer before this). `fmi3`: the
/// folders are FMI 3.0 platform tuples (fmi3_binary_file_name), else FMI 2.0 platforms.
std::vector<platform_binary> list_platform_binaries(const std::filesystem::path& fmu_root,
                                                    std::string_view model_identifier, bool fmi3 = false);

/// The platform this master loads binaries for ("linux64").
inline constexpr std::string_view host_platform = "linux64";
/// The FMI 3.0 platform tuple this master loads binaries for ("x86_64-linux").
inline constexpr std::string_view host_platform_tuple = "x86_64-linux";

} // namespace flm::master
