// "did you mean" hints for misspelled names.
#pragma once

#include <string>
#include <vector>

namespace isoring::engine {

// Edit distance between two strings (insertions, deletions, substitutions).
int edit_distance(const std::string& a, const std::string& b);

// The closest candidate when it is close enough to be a likely typo, or the one candidate that `word`
// abbreviates ("lin" for "linear"); else empty.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean \"x\"?)" or "", ready to append to a message.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace isoring::engine
