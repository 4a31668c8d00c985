#!/usr/bin/python3
"""Writes the binary cases of the bad-input catalogue (pickles, graph pickles, HDF5 datasets and perception caches).

Usage: make_cases.py DIRECTORY (a copy of this catalogue), with Debian's python3 (h5py).
tests/app/bad_inputs_test.py runs it on a temporary copy before every run: the binary cases are made,
never committed. Every case is synthetic: nothing here is derived from the dataset. Each case
NAME.ext lands beside its NAME.ext.expect (written by hand, committed).
"""

import os
import pickle
import struct
import sys

import h5py
import numpy as np


def image(**changes):
    entry = {"Danger Level": [0, 1, 2, 12, 0], "Keywords": ["fire"], "img_path": "test/M/S/img1.png",
             "mode": 4, "entropy": 0.5, "median": 4.0, "Language": [("fire", 5)], "category": "test"}
    entry.update(changes)
    return entry


# A pickle that stores the integer 1 in memo slot 2³¹ − 1 (LONG_BINPUT), then stops.
MEMO_BOMB = b"\x80\x03K\x01r\xff\xff\xff\x7f."


def write_pickle(root, name, tree):
    with open(os.path.join(root, "pickle", name), "wb") as stream:
        stream.write(pickle.dumps(tree, protocol=3))


def pickles(root):
    os.makedirs(os.path.join(root, "pickle"), exist_ok=True)
    write_pickle(root, "four_votes.p", {"M": {"S": {"1": image(**{"Danger Level": [1, 2, 3, 4]})}}})
    write_pickle(root, "unknown_category.p", {"M": {"S": {"1": image(category="holdout")}}})
    write_pickle(root, "rating_out_of_range.p", {"M": {"S": {"1": image(Language=[("fire", 7)])}}})
    write_pickle(root, "scene_in_two_splits.p", {"M": {"S": {"1": image(category="train"),
                                                       "2": image(category="val", img_path="val/M/S/img2.png")}}})
    write_pickle(root, "duplicate_img_path.p", {"M": {"S": {"1": image(), "2": image()}}})
    write_pickle(root, "not_a_dict.p", [1, 2, 3])
    write_pickle(root, "mode_out_of_range.p", {"M": {"S": {"1": image(mode=9)}}})
    write_pickle(root, "text_votes.p", {"M": {"S": {"1": image(**{"Danger Level": ["1", "2", "3", "4", "5"]})}}})
    write_pickle(root, "no_images.p", {})
    # A pickle that would run a command when loaded by an unrestricted unpickler.
    command = b"touch /tmp/hazsim-bad-input-ran"
    with open(os.path.join(root, "pickle", "foreign_global.p"), "wb") as stream:
        stream.write(b"\x80\x02cos\nsystem\nX" + struct.pack("<I", len(command)) + command + b"\x85R.")
    # A numpy scalar of a type the importer does not decode (complex128).
    with open(os.path.join(root, "pickle", "numpy_complex.p"), "wb") as stream:
        stream.write(b"\x80\x03cnumpy.core.multiarray\nscalar\ncnumpy\ndtype\nX\x03\x00\x00\x00c16K\x00K\x01\x87R"
                     b"(K\x03X\x01\x00\x00\x00<NNNJ\xff\xff\xff\xffJ\xff\xff\xff\xffK\x00tbC\x10" + bytes(16) + b"\x86R.")
    with open(os.path.join(root, "pickle", "memo_bomb.p"), "wb") as stream:
        stream.write(MEMO_BOMB)
    good = pickle.dumps({"M": {"S": {"1": image()}}}, protocol=3)
    with open(os.path.join(root, "pickle", "truncated.p"), "wb") as stream:
        stream.write(good[: len(good) // 2])
    with open(os.path.join(root, "pickle", "binary_junk.p"), "wb") as stream:
        stream.write(bytes(range(256)) * 4)


def dataset_file(root, name, version=1, filetype="hazsim-dataset", drop=None, change=None):
    """A minimal valid one-image `hazsim-dataset` file, then one thing broken."""
    path = os.path.join(root, "dataset", name)
    with h5py.File(path, "w", track_order=False) as f:
        f.attrs["filetype"] = filetype
        f.attrs["version"] = np.int64(version)
        f.attrs["source_sha256"] = "0" * 64
        f.attrs["levels"] = np.int64(5)
        text = h5py.string_dtype()
        images = f.create_group("images")
        columns = {
            "movie": np.array(["M"], dtype=object), "scene": np.array(["S"], dtype=object),
            "key": np.array(["1"], dtype=object), "img_path": np.array(["test/M/S/img1.png"], dtype=object),
            "split": np.array([2], dtype=np.uint8), "votes": np.array([[0, 1, 2, 12, 0]], dtype=np.int32),
            "mode": np.array([4], dtype=np.int32), "entropy": np.array([0.5]), "median": np.array([4.0]),
        }
        keywords = {"image": np.array([0], dtype=np.int32), "text": np.array(["fire"], dtype=object),
                    "rating": np.array([5], dtype=np.int32)}
        if change:
            change(columns, keywords)
        for key, value in columns.items():
            if drop == "images/" + key:
                continue
            images.create_dataset(key, data=value, dtype=text if value.dtype == object else value.dtype)
        images.attrs["split_names"] = "train,val,test"
        group = f.create_group("keywords")
        for key, value in keywords.items():
            group.create_dataset(key, data=value, dtype=text if value.dtype == object else value.dtype)
        if drop == "keywords":
            del f["keywords"]


def datasets(root):
    os.makedirs(os.path.join(root, "dataset"), exist_ok=True)
    dataset_file(root, "version_2.h5", version=2)
    dataset_file(root, "wrong_filetype.h5", filetype="hazsim-embeddings")
    dataset_file(root, "missing_votes.h5", drop="images/votes")
    dataset_file(root, "missing_keywords.h5", drop="keywords")
    dataset_file(root, "votes_wrong_shape.h5",
                 change=lambda c, k: c.update(votes=np.array([[0, 1, 2, 12]], dtype=np.int32)))
    dataset_file(root, "bad_split_code.h5", change=lambda c, k: c.update(split=np.array([7], dtype=np.uint8)))
    dataset_file(root, "nan_entropy.h5", change=lambda c, k: c.update(entropy=np.array([np.nan])))
    dataset_file(root, "negative_keyword_image.h5", change=lambda c, k: k.update(image=np.array([-1], dtype=np.int32)))
    dataset_file(root, "text_votes.h5", change=lambda c, k: c.update(votes=np.array(["x"], dtype=object)))
    with h5py.File(os.path.join(root, "dataset", "no_filetype.h5"), "w") as f:
        f.create_group("images")
    with open(os.path.join(root, "dataset", "empty.h5"), "wb"):
        pass
    with open(os.path.join(root, "dataset", "not_hdf5.h5"), "wb") as stream:
        stream.write(b"this is not an HDF5 file\n" * 10)
    with open(os.path.join(root, "dataset", "version_2.h5"), "rb") as stream:
        whole = stream.read()
    with open(os.path.join(root, "dataset", "truncated.h5"), "wb") as stream:
        stream.write(whole[: len(whole) // 3])


def cache_file(root, name, filetype, version=1):
    """A perception cache that fails its layout check (the simulator checks filetype and version first)."""
    with h5py.File(os.path.join(root, "caches", name), "w") as f:
        f.attrs["filetype"] = filetype
        f.attrs["version"] = np.int64(version)
        f.create_group("images")


def caches(root):
    os.makedirs(os.path.join(root, "caches"), exist_ok=True)
    cache_file(root, "vision_version_2.h5", "hazsim-vision-cache", version=2)
    cache_file(root, "vision_is_a_language_cache.h5", "hazsim-language-cache")
    cache_file(root, "language_version_0.h5", "hazsim-language-cache", version=0)
    cache_file(root, "language_is_a_dataset.h5", "hazsim-dataset")
    with h5py.File(os.path.join(root, "caches", "vision_no_filetype.h5"), "w") as f:
        f.create_group("images")
    with open(os.path.join(root, "caches", "vision_version_2.h5"), "rb") as stream:
        whole = stream.read()
    with open(os.path.join(root, "caches", "language_truncated.h5"), "wb") as stream:
        stream.write(whole[: len(whole) // 3])
    with open(os.path.join(root, "caches", "vision_binary_junk.h5"), "wb") as stream:
        stream.write(bytes(range(256)) * 4)


def map_file(root, name, filetype="hazsim-map", version=1, change=None):
    """A valid 2 x 3 grid as a `hazsim-map` file (docs/data-formats.md), then one thing broken."""
    arrays = {
        "id": np.arange(6, dtype=np.int64),
        "x": np.array([0, 1, 2, 0, 1, 2], dtype=np.float64), "y": np.array([0, 0, 0, 1, 1, 1], dtype=np.float64),
        "has_position": np.ones(6, dtype=np.uint8), "exit": np.array([0, 1, 0, 0, 0, 0], dtype=np.uint8),
        "link_offsets": np.array([0, 2, 4, 5, 6, 7, 7], dtype=np.uint64),
        "link_targets": np.array([1, 3, 2, 4, 5, 4, 5], dtype=np.uint32),
    }
    if change:
        change(arrays)
    with h5py.File(os.path.join(root, "map", name), "w") as f:
        f.attrs["filetype"] = filetype
        f.attrs["version"] = np.int64(version)
        f.attrs["directed"] = np.int64(0)
        f.attrs["name"] = "grid"
        for key, value in arrays.items():
            if value is not None:
                f.create_dataset(key, data=value)


def maps(root):
    os.makedirs(os.path.join(root, "map"), exist_ok=True)
    map_file(root, "binary_version_2.h5", version=2)
    map_file(root, "binary_wrong_filetype.h5", filetype="hazsim-dataset")
    map_file(root, "binary_offsets_not_monotone.h5",
             change=lambda a: a.update(link_offsets=np.array([0, 2, 1, 5, 6, 7, 7], dtype=np.uint64)))
    map_file(root, "binary_offsets_past_the_end.h5",
             change=lambda a: a.update(link_offsets=np.array([0, 2, 4, 5, 6, 7, 9], dtype=np.uint64)))
    map_file(root, "binary_target_out_of_range.h5",
             change=lambda a: a.update(link_targets=np.array([1, 3, 2, 4, 9, 4, 5], dtype=np.uint32)))
    map_file(root, "binary_self_loop.h5",
             change=lambda a: a.update(link_targets=np.array([1, 3, 2, 4, 2, 4, 5], dtype=np.uint32)))
    map_file(root, "binary_duplicate_link.h5",
             change=lambda a: a.update(link_targets=np.array([1, 1, 2, 4, 5, 4, 5], dtype=np.uint32)))
    map_file(root, "binary_nan_coordinate.h5",
             change=lambda a: a.update(y=np.array([0, 0, np.nan, 1, 1, 1])))
    map_file(root, "binary_duplicate_id.h5", change=lambda a: a.update(id=np.array([0, 1, 2, 3, 1, 5], dtype=np.int64)))
    map_file(root, "binary_missing_exit.h5", change=lambda a: a.update(exit=None))
    map_file(root, "binary_short_x.h5", change=lambda a: a.update(x=np.zeros(5)))
    map_file(root, "binary_exit_flag_2.h5", change=lambda a: a.update(exit=np.array([0, 2, 0, 0, 0, 0], dtype=np.uint8)))
    map_file(root, "binary_negative_length.h5", change=lambda a: a.update(link_length=np.array([1, 1, -3, 1, 1, 1, 1.0])))
    map_file(root, "binary_infinite_time.h5", change=lambda a: a.update(link_time=np.array([np.nan, 1, np.inf, 1, 1, 1, 1])))
    map_file(root, "binary_link_kind_3.h5", change=lambda a: a.update(link_kind=np.array([0, 0, 1, 3, 0, 0, 0], dtype=np.uint8)))
    map_file(root, "binary_elevator_without_time.h5",
             change=lambda a: a.update(link_kind=np.array([0, 2, 0, 0, 0, 0, 0], dtype=np.uint8)))
    with open(os.path.join(root, "map", "binary_version_2.h5"), "rb") as stream:
        whole = stream.read()
    with open(os.path.join(root, "map", "binary_truncated.h5"), "wb") as stream:
        stream.write(whole[: len(whole) // 3])
    with open(os.path.join(root, "map", "binary_junk.h5"), "wb") as stream:
        stream.write(bytes(range(256)) * 4)


def graph_pickles(root):
    """python-igraph pickles (the MESPP graphs' format) that are not building graphs."""
    import igraph  # python3-igraph, installed by the set-up
    directory = os.path.join(root, "graph_pickle")
    os.makedirs(directory, exist_ok=True)

    def write(name, graph):
        with open(os.path.join(directory, name), "wb") as stream:
            stream.write(pickle.dumps(graph, protocol=3))

    write("not_a_graph.p", {"vertices": 3, "links": [(0, 1)]})
    write("directed.p", igraph.Graph(n=3, edges=[(0, 1), (1, 2)], directed=True))
    write("loop.p", igraph.Graph(n=3, edges=[(0, 1), (1, 1)]))
    write("repeated_link.p", igraph.Graph(n=3, edges=[(0, 1), (1, 0)]))
    write("no_vertices.p", igraph.Graph(n=0))
    repeated = igraph.Graph(n=3, edges=[(0, 1), (1, 2)])
    repeated.vs["label"] = [1, 2, 2]
    write("repeated_label.p", repeated)
    disagreeing = igraph.Graph(n=3, edges=[(0, 1), (1, 2)])
    disagreeing.vs["label"] = [1, 2, 3]
    disagreeing.vs["neighbors"] = [[1], [0, 2], [0]]
    write("neighbors_disagree.p", disagreeing)
    # A pickle that would run a command when loaded by an unrestricted unpickler.
    command = b"touch /tmp/hazsim-bad-input-ran"
    with open(os.path.join(directory, "foreign_global.p"), "wb") as stream:
        stream.write(b"\x80\x02cos\nsystem\nX" + struct.pack("<I", len(command)) + command + b"\x85R.")
    # One memo index of 2³¹ − 1: CPython's unpickler would size its memo to it (gigabytes) first.
    with open(os.path.join(directory, "memo_bomb.p"), "wb") as stream:
        stream.write(MEMO_BOMB)
    good = pickle.dumps(disagreeing, protocol=3)
    with open(os.path.join(directory, "truncated.p"), "wb") as stream:
        stream.write(good[: len(good) // 2])


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_cases.py DIRECTORY")
    pickles(sys.argv[1])
    graph_pickles(sys.argv[1])
    datasets(sys.argv[1])
    caches(sys.argv[1])
    maps(sys.argv[1])
