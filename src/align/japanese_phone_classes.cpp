#include "align/japanese_phone_classes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"

namespace vocalip {
int japanese_class_reach(const JapanesePhoneClasses& model) {
  int reach = 0;
  for (int tap : model.taps) reach = std::max(reach, std::abs(tap));
  return reach + model.tap_frames;
}

std::vector<double> japanese_class_features(const FramePosteriors& posteriors, const JapanesePhoneClasses& model, size_t from,
                                            size_t to) {
  const TapMeans means(posteriors, model.inputs, model.taps, model.tap_frames, "the Japanese phone classes need");
  const size_t width = model.features();
  to = std::min(to, posteriors.frames());
  from = std::min(from, to);
  std::vector<double> out((to - from) * width);
  for (size_t f = from; f < to; ++f) {
    double* x = &out[(f - from) * width];
    *x++ = 1;
    means.at(long(f), x);
    for (size_t j = 1; j < width; ++j, ++x) *x = std::log(std::max(model.floor, *x));
  }
  return out;
}

std::vector<double> japanese_class_scores(const FramePosteriors& posteriors, const JapanesePhoneClasses& model, size_t from,
                                          size_t to) {
  const std::vector<double> x = japanese_class_features(posteriors, model, from, to);
  const size_t width = model.features(), classes = model.names.size(), frames = x.size() / width;
  std::vector<double> out(frames * classes);
  for (size_t f = 0; f < frames; ++f)
    for (size_t k = 0; k < classes; ++k) {
      const double* row = &x[f * width];
      const std::vector<double>& w = model.coefficients[k];
      double s = 0;
      for (size_t j = 0; j < width; ++j) s += w[j] * row[j];
      out[f * classes + k] = s;
    }
  return out;
}

JapanesePhoneClasses parse_japanese_phone_classes(std::string_view tsv, std::string_view source) {
  JapanesePhoneClasses m;
  std::set<std::string> seen;
  std::map<std::pair<std::string, std::string>, std::pair<double, int>> transitions;  // (from, to) -> (log P, line)
  for (const TsvRow& row : parse_tsv(tsv)) {
    const std::string where = std::string(source) + " line " + std::to_string(row.line);
    auto fail = [&](const std::string& what) { throw Error(where + ": " + what); };
    const std::string& key = row.fields.front();
    if (key == "class") {
      if (!seen.count("floor")) fail("a class before the inputs, taps, tap_frames and floor rows");
      if (row.fields.size() != 3 + m.features())
        fail("a class needs a name, a phone and " + std::to_string(m.features()) + " coefficients (1 + taps x inputs), not " +
             std::to_string(row.fields.size() < 3 ? 0 : row.fields.size() - 3));
      if (std::find(m.names.begin(), m.names.end(), row.fields[1]) != m.names.end())
        fail("class '" + row.fields[1] + "' is given twice");
      m.names.push_back(row.fields[1]);
      m.phones.push_back(row.fields[2]);
      std::vector<double> w;
      for (size_t i = 3; i < row.fields.size(); ++i) w.push_back(tsv_number(row.fields[i], where));
      m.coefficients.push_back(std::move(w));
      continue;
    }
    if (key == "transition") {
      if (row.fields.size() != 4) fail("a transition is FROM TO LOG-PROBABILITY");
      const double logp = tsv_number(row.fields[3], where);
      if (logp > 0) fail("a log probability must be at most 0, not " + row.fields[3]);
      if (!transitions.emplace(std::pair(row.fields[1], row.fields[2]), std::pair(logp, row.line)).second)
        fail("transition " + row.fields[1] + " -> " + row.fields[2] + " is given twice");
      continue;
    }
    if (!seen.insert(key).second) fail("'" + key + "' is given twice");
    if (key == "inputs") {
      m.inputs.assign(row.fields.begin() + 1, row.fields.end());
      if (m.inputs.empty() || std::set<std::string>(m.inputs.begin(), m.inputs.end()).size() != m.inputs.size())
        fail("inputs must be named, each once");
    } else if (key == "taps" || key == "tap_frames") {
      std::vector<int> values;
      for (size_t i = 1; i < row.fields.size(); ++i) {
        const double v = tsv_number(row.fields[i], where);
        if (v != std::floor(v) || std::abs(v) > 1000) fail(key + " must be whole numbers of frames, at most 1000");
        values.push_back(int(v));
      }
      if (values.empty()) fail("no " + key);
      if (key == "taps")
        m.taps = values;
      else if (values.size() != 1 || values[0] < 1)
        fail("tap_frames must be one number of at least 1");
      else
        m.tap_frames = values[0];
    } else if (key == "floor") {
      if (row.fields.size() != 2) fail("floor must be one number");
      m.floor = tsv_number(row.fields[1], where);
      if (!(m.floor > 0 && m.floor < 1)) fail("floor must be between 0 and 1");
      for (const char* needed : {"inputs", "taps", "tap_frames"})
        if (!seen.count(needed)) fail(std::string("floor before the ") + needed + " row");
    } else {
      fail("unknown row '" + key + "' (expected inputs, taps, tap_frames, floor, class, transition)");
    }
  }
  if (m.names.size() < 2) throw Error(std::string(source) + ": fewer than two classes");
  const size_t n = m.names.size();
  m.transitions.assign(n * n, -INFINITY);
  for (const auto& [pair, value] : transitions) {
    const auto from = std::find(m.names.begin(), m.names.end(), pair.first),
               to = std::find(m.names.begin(), m.names.end(), pair.second);
    const std::string where = std::string(source) + " line " + std::to_string(value.second);
    if (from == m.names.end() || to == m.names.end())
      throw Error(where + ": transition " + pair.first + " -> " + pair.second + " names a class that is not given");
    if (from == to) throw Error(where + ": a transition from a class to itself (" + pair.first + ")");
    m.transitions[size_t(from - m.names.begin()) * n + size_t(to - m.names.begin())] = value.first;
  }
  for (size_t a = 0; a < n; ++a)
    for (size_t b = 0; b < n; ++b)
      if (a != b && m.transitions[a * n + b] == -INFINITY)
        throw Error(std::string(source) + ": no transition " + m.names[a] + " -> " + m.names[b]);
  return m;
}

std::string japanese_phone_classes_tsv(const JapanesePhoneClasses& m, std::string_view comment) {
  std::string out = tsv_comment(comment);
  out += "inputs";
  for (const std::string& c : m.inputs) out += "\t" + c;
  out += "\ntaps";
  for (int t : m.taps) out += "\t" + std::to_string(t);
  out += "\ntap_frames\t" + std::to_string(m.tap_frames) + "\nfloor\t" + tsv_number_text(m.floor) + "\n";
  for (size_t k = 0; k < m.names.size(); ++k) {
    out += "class\t" + m.names[k] + "\t" + m.phones[k];
    for (double v : m.coefficients[k]) out += "\t" + tsv_number_text(v);
    out += "\n";
  }
  const size_t n = m.names.size();
  for (size_t a = 0; a < n; ++a)
    for (size_t b = 0; b < n; ++b)
      if (a != b)
        out += "transition\t" + m.names[a] + "\t" + m.names[b] + "\t" + tsv_number_text(m.transitions[a * n + b]) + "\n";
  return out;
}

const JapanesePhoneClasses& default_japanese_phone_classes() {
  static const JapanesePhoneClasses model = [] {
    constexpr const char* kName = "recognition/ja_phone_classes.tsv";
    auto text = embedded_file(kName);
    if (!text) throw Error(std::string("internal: ") + kName + " is not embedded in this build");
    return parse_japanese_phone_classes(*text, kName);
  }();
  return model;
}

}  // namespace vocalip
