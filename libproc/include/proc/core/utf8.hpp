// UTF-8 checks for metadata that must be valid text (JSON, XML, glTF) but
// comes from file names and command lines, which need not be.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace proc {

/// The length of the valid UTF-8 sequence starting at text[at] (1 … 4),
/// or 0 if the bytes there are not one (overlong, surrogate, past U+10FFFF,
/// truncated).
std::size_t utf8Length(std::string_view text, std::size_t at);

/// `text` with every byte that is not part of a valid UTF-8 sequence
/// replaced by U+FFFD: safe for JSON, XML and glTF (metadata made of file
/// names and command lines, which need not be UTF-8).
std::string validUtf8(std::string_view text);

}  // namespace proc
