#include "hazsim/language/language_data.hpp"

#include "hazsim/data/keyword_text.hpp"

#include <stdexcept>
#include <unordered_map>

namespace hazsim {

TextFeature text_feature(std::string_view normalized, const EmbeddingStore& store) {
  TextFeature feature;
  const std::vector<std::string> words = split_words(normalized);
  std::vector<double> sum(static_cast<std::size_t>(store.dimensions()), 0.0);
  std::size_t found = 0;
  for (const std::string& word : words) {
    if (const auto vector = store.find(word)) {
      for (std::size_t j = 0; j < sum.size(); ++j) {
        sum[j] += static_cast<double>((*vector)[j]);
      }
      ++found;
    }
  }
  if (found == 0) {
    return feature;
  }
  if (words.size() == 1) {
    feature.kind = KeywordKind::single_word;
  } else {
    feature.kind = KeywordKind::multi_word;
    for (double& value : sum) {
      value /= static_cast<double>(found);
    }
  }
  feature.vector = std::move(sum);
  return feature;
}

KeywordFeatures keyword_features(const Dataset& dataset, const EmbeddingStore& store) {
  KeywordFeatures features;
  features.dimensions = store.dimensions();
  std::unordered_map<std::string, std::uint32_t> text_index;
  std::vector<TextFeature> text_features;
  for (const KeywordTuple& tuple : dataset.keywords()) {
    std::string normalized = normalize_keyword(tuple.text);
    auto [it, inserted] = text_index.emplace(normalized, static_cast<std::uint32_t>(features.texts.size()));
    if (inserted) {
      text_features.push_back(text_feature(normalized, store));
      features.texts.push_back(std::move(normalized));
    }
    features.text_of_tuple.push_back(it->second);
  }
  features.text_vectors = FeatureMatrix::Zero(static_cast<Eigen::Index>(features.texts.size()), features.dimensions);
  for (std::size_t t = 0; t < text_features.size(); ++t) {
    features.text_kind.push_back(text_features[t].kind);
    for (std::size_t j = 0; j < text_features[t].vector.size(); ++j) {
      features.text_vectors(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(j)) = text_features[t].vector[j];
    }
  }
  return features;
}

std::vector<std::size_t> LanguageTuples::of(std::initializer_list<Split> splits) const {
  std::vector<std::size_t> tuples;
  for (Split split : splits) {
    const auto& part = by_split[static_cast<std::size_t>(split)];
    tuples.insert(tuples.end(), part.begin(), part.end());
  }
  std::sort(tuples.begin(), tuples.end());
  return tuples;
}

LanguageTuples language_tuples(const Dataset& dataset, const KeywordFeatures& features) {
  LanguageTuples result;
  const auto& keywords = dataset.keywords();
  for (std::size_t t = 0; t < keywords.size(); ++t) {
    const auto split = static_cast<std::size_t>(dataset.images()[keywords[t].image].split);
    LanguageSplitCounts& counts = result.counts[split];
    ++counts.tuples;
    const std::string& text = features.texts[features.text_of_tuple[t]];
    if (!is_single_word(text)) {
      continue;
    }
    ++counts.single_word;
    if (features.kind_of_tuple(t) == KeywordKind::out_of_vocabulary) {
      ++counts.out_of_vocabulary;
      continue;
    }
    ++counts.used;
    result.by_split[split].push_back(t);
  }
  return result;
}

FeatureMatrix tuple_features(const KeywordFeatures& features, std::span<const std::size_t> tuples) {
  FeatureMatrix rows(static_cast<Eigen::Index>(tuples.size()), features.dimensions);
  for (std::size_t i = 0; i < tuples.size(); ++i) {
    rows.row(static_cast<Eigen::Index>(i)) = features.text_vectors.row(features.text_of_tuple[tuples[i]]);
  }
  return rows;
}

std::vector<int> tuple_ratings(const Dataset& dataset, std::span<const std::size_t> tuples) {
  std::vector<int> ratings;
  ratings.reserve(tuples.size());
  for (std::size_t t : tuples) {
    ratings.push_back(dataset.keywords()[t].rating);
  }
  return ratings;
}

std::vector<int> tuple_image_modes(const Dataset& dataset, std::span<const std::size_t> tuples) {
  std::vector<int> modes;
  modes.reserve(tuples.size());
  for (std::size_t t : tuples) {
    modes.push_back(dataset.images()[dataset.keywords()[t].image].mode);
  }
  return modes;
}

std::vector<int> predict_tuples(const Classifier& model, const KeywordFeatures& features,
                                std::span<const std::size_t> tuples) {
  std::unordered_map<std::uint32_t, std::size_t> row_of_text;
  std::vector<std::uint32_t> texts;
  for (std::size_t t : tuples) {
    const std::uint32_t text = features.text_of_tuple[t];
    if (features.text_kind[text] == KeywordKind::out_of_vocabulary) {
      throw std::invalid_argument("predict_tuples: a tuple without a feature vector");
    }
    if (row_of_text.emplace(text, texts.size()).second) {
      texts.push_back(text);
    }
  }
  FeatureMatrix rows(static_cast<Eigen::Index>(texts.size()), features.dimensions);
  for (std::size_t r = 0; r < texts.size(); ++r) {
    rows.row(static_cast<Eigen::Index>(r)) = features.text_vectors.row(texts[r]);
  }
  const std::vector<int> by_text = model.predict(rows);
  std::vector<int> levels;
  levels.reserve(tuples.size());
  for (std::size_t t : tuples) {
    levels.push_back(by_text[row_of_text.at(features.text_of_tuple[t])]);
  }
  return levels;
}

} // namespace hazsim
