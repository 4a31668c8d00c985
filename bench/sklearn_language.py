#!/usr/bin/python3
"""The language benchmark's reference: scikit-learn on the same features as `hazsim perceive language`.

Builds the training tuples exactly as hazsim does (single-word keywords, trimmed and lower-cased,
with a GloVe vector; the dataset's splits), fits the same 8 models on train and scores them on the
test tuples against their ratings, timing each fit and prediction, one model after the other as
scikit-learn runs them. With --folds K it also times the K-fold SVM-rbf likelihood over the scenes
of train+val, with hazsim's fold assignment. For `make bench` only: hazsim does not depend on it.

Usage: sklearn_language.py DATASET.h5 GLOVE.h5 [--folds K]
"""

import argparse
import sys
import time

import h5py
import numpy as np
import sklearn
from sklearn.linear_model import LogisticRegression
from sklearn.neighbors import KNeighborsClassifier
from sklearn.svm import SVC


def load_tuples(dataset_path, store_path):
    with h5py.File(store_path, "r") as store:
        vectors = store["vectors"][...]
        vocabulary = store["vocabulary"][...].tobytes()
        offsets = store["vocabulary_offsets"][...]
    index = {vocabulary[offsets[i]:offsets[i + 1]].decode(): i for i in range(len(offsets) - 1)}
    with h5py.File(dataset_path, "r") as dataset:
        texts = dataset["keywords/text"].asstr()[...]
        ratings = dataset["keywords/rating"][...]
        image = dataset["keywords/image"][...]
        split = dataset["images/split"][...]
        movie = dataset["images/movie"].asstr()[...]
        scene = dataset["images/scene"].asstr()[...]
        mode = dataset["images/mode"][...]
    scene_ids = {}
    scene_of_image = np.array([scene_ids.setdefault((m, s), len(scene_ids)) for m, s in zip(movie, scene)])
    rows, kept = [], []
    for t, text in enumerate(texts):
        word = text.strip(" \t\n\r\f\v").lower()
        if not word or any(c in word for c in " \t\n\r\f\v"):
            continue
        if word in index:
            rows.append(index[word])
            kept.append(t)
    kept = np.array(kept)
    features = vectors[np.array(rows)].astype(np.float64)  # as hazsim: float32 vectors, float64 features
    tuple_split = split[image[kept]]
    return features, ratings[kept], tuple_split, scene_of_image[image[kept]], mode[image[kept]]


def metrics(predicted, truth):
    error = predicted.astype(int) - truth.astype(int)
    return 100 * np.mean(error == 0), np.sqrt(np.mean(error ** 2)), 100 * np.mean(np.abs(error) <= 1)


def models():
    yield from ((f"{k}-NN", KNeighborsClassifier(n_neighbors=k)) for k in (1, 3, 5, 11))
    yield "LR", LogisticRegression(C=1.0, solver="liblinear")  # hazsim's LR: liblinear, one-vs-rest
    yield "SVM-linear", SVC(kernel="linear", C=1.0)
    yield "SVM-poly", SVC(kernel="poly", degree=3, gamma="scale", C=1.0)
    yield "SVM-rbf", SVC(kernel="rbf", gamma="scale", C=1.0)


def scene_folds(scene_of_item, folds):
    """hazsim's assignment: scenes by decreasing size (ties: lower index), each to the smallest fold."""
    sizes = np.bincount(scene_of_item)
    order = sorted((s for s in range(len(sizes)) if sizes[s] > 0), key=lambda s: (-sizes[s], s))
    fold_of_scene = np.full(len(sizes), -1)
    totals = [0] * folds
    for s in order:
        f = min(range(folds), key=lambda f: (totals[f], f))
        fold_of_scene[s] = f
        totals[f] += sizes[s]
    return fold_of_scene[scene_of_item]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset")
    parser.add_argument("store")
    parser.add_argument("--folds", type=int, default=0, help="also time the K-fold SVM-rbf likelihood")
    args = parser.parse_args()
    features, ratings, split, scenes, modes = load_tuples(args.dataset, args.store)
    train, test = split == 0, split == 2
    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}; tuples train {train.sum()}, "
          f"val {(split == 1).sum()}, test {test.sum()}")
    total = 0.0
    print(f"{'model':<12}{'top-1':>7}{'RMSE':>7}{'off-by-1':>9}{'seconds':>10}")
    for name, model in models():
        start = time.perf_counter()
        model.fit(features[train], ratings[train])
        predicted = model.predict(features[test])
        seconds = time.perf_counter() - start
        total += seconds
        top1, rmse, off1 = metrics(predicted, ratings[test])
        print(f"{name:<12}{top1:7.1f}{rmse:7.2f}{off1:9.1f}{seconds:10.1f}", flush=True)
    print(f"sklearn table (8 models, one after the other): {total:.1f} s")
    if args.folds:
        pooled = split != 2
        fold = scene_folds(scenes[pooled], args.folds)
        x, y = features[pooled], ratings[pooled]
        start = time.perf_counter()
        correct = 0
        for f in range(args.folds):
            model = SVC(kernel="rbf", gamma="scale", C=1.0).fit(x[fold != f], y[fold != f])
            correct += np.sum(model.predict(x[fold == f]) == modes[pooled][fold == f])
        seconds = time.perf_counter() - start
        print(f"sklearn {args.folds}-fold SVM-rbf likelihood: {seconds:.1f} s "
              f"(held-out predictions equal to the image's mode: {100 * correct / len(y):.1f} %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
