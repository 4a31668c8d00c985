#!/usr/bin/python3
"""Writes the binary cases of the bad-input catalogue (pickles, HDF5 datasets and perception caches).

Run with Debian's python3 (h5py) from this directory; the files it writes are committed, so the
catalogue does not depend on this script at test time. Every case is synthetic: nothing here is
derived from the dataset. Each case NAME.ext sits beside NAME.ext.expect (written by hand).
"""

import os
import pickle
import struct

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def image(**changes):
    entry = {"Danger Level": [0, 1, 2, 12, 0], "Keywords": ["fire"], "img_path": "test/M/S/img1.png",
             "mode": 4, "entropy": 0.5, "median": 4.0, "Language": [("fire", 5)], "category": "test"}
    entry.update(changes)
    return entry


def write_pickle(name, tree):
    with open(os.path.join(HERE, "pickle", name), "wb") as stream:
        stream.write(pickle.dumps(tree, protocol=3))


def pickles():
    os.makedirs(os.path.join(HERE, "pickle"), exist_ok=True)
    write_pickle("four_votes.p", {"M": {"S": {"1": image(**{"Danger Level": [1, 2, 3, 4]})}}})
    write_pickle("unknown_category.p", {"M": {"S": {"1": image(category="holdout")}}})
    write_pickle("rating_out_of_range.p", {"M": {"S": {"1": image(Language=[("fire", 7)])}}})
    write_pickle("scene_in_two_splits.p", {"M": {"S": {"1": image(category="train"),
                                                       "2": image(category="val", img_path="val/M/S/img2.png")}}})
    write_pickle("duplicate_img_path.p", {"M": {"S": {"1": image(), "2": image()}}})
    write_pickle("not_a_dict.p", [1, 2, 3])
    write_pickle("mode_out_of_range.p", {"M": {"S": {"1": image(mode=9)}}})
    write_pickle("text_votes.p", {"M": {"S": {"1": image(**{"Danger Level": ["1", "2", "3", "4", "5"]})}}})
    write_pickle("no_images.p", {})
    # A pickle that would run a command when loaded by an unrestricted unpickler.
    command = b"touch /tmp/hazsim-bad-input-ran"
    with open(os.path.join(HERE, "pickle", "foreign_global.p"), "wb") as stream:
        stream.write(b"\x80\x02cos\nsystem\nX" + struct.pack("<I", len(command)) + command + b"\x85R.")
    # A numpy scalar of a type the importer does not decode (complex128).
    with open(os.path.join(HERE, "pickle", "numpy_complex.p"), "wb") as stream:
        stream.write(b"\x80\x03cnumpy.core.multiarray\nscalar\ncnumpy\ndtype\nX\x03\x00\x00\x00c16K\x00K\x01\x87R"
                     b"(K\x03X\x01\x00\x00\x00<NNNJ\xff\xff\xff\xffJ\xff\xff\xff\xffK\x00tbC\x10" + bytes(16) + b"\x86R.")
    good = pickle.dumps({"M": {"S": {"1": image()}}}, protocol=3)
    with open(os.path.join(HERE, "pickle", "truncated.p"), "wb") as stream:
        stream.write(good[: len(good) // 2])
    with open(os.path.join(HERE, "pickle", "binary_junk.p"), "wb") as stream:
        stream.write(bytes(range(256)) * 4)


def dataset_file(name, version=1, filetype="hazsim-dataset", drop=None, change=None):
    """A minimal valid one-image `hazsim-dataset` file, then one thing broken."""
    path = os.path.join(HERE, "dataset", name)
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


def datasets():
    os.makedirs(os.path.join(HERE, "dataset"), exist_ok=True)
    dataset_file("version_2.h5", version=2)
    dataset_file("wrong_filetype.h5", filetype="hazsim-embeddings")
    dataset_file("missing_votes.h5", drop="images/votes")
    dataset_file("missing_keywords.h5", drop="keywords")
    dataset_file("votes_wrong_shape.h5",
                 change=lambda c, k: c.update(votes=np.array([[0, 1, 2, 12]], dtype=np.int32)))
    dataset_file("bad_split_code.h5", change=lambda c, k: c.update(split=np.array([7], dtype=np.uint8)))
    dataset_file("nan_entropy.h5", change=lambda c, k: c.update(entropy=np.array([np.nan])))
    dataset_file("negative_keyword_image.h5", change=lambda c, k: k.update(image=np.array([-1], dtype=np.int32)))
    dataset_file("text_votes.h5", change=lambda c, k: c.update(votes=np.array(["x"], dtype=object)))
    with h5py.File(os.path.join(HERE, "dataset", "no_filetype.h5"), "w") as f:
        f.create_group("images")
    with open(os.path.join(HERE, "dataset", "empty.h5"), "wb"):
        pass
    with open(os.path.join(HERE, "dataset", "not_hdf5.h5"), "wb") as stream:
        stream.write(b"this is not an HDF5 file\n" * 10)
    with open(os.path.join(HERE, "dataset", "version_2.h5"), "rb") as stream:
        whole = stream.read()
    with open(os.path.join(HERE, "dataset", "truncated.h5"), "wb") as stream:
        stream.write(whole[: len(whole) // 3])


def cache_file(name, filetype, version=1):
    """A perception cache that fails its layout check (the simulator checks filetype and version first)."""
    with h5py.File(os.path.join(HERE, "caches", name), "w") as f:
        f.attrs["filetype"] = filetype
        f.attrs["version"] = np.int64(version)
        f.create_group("images")


def caches():
    os.makedirs(os.path.join(HERE, "caches"), exist_ok=True)
    cache_file("vision_version_2.h5", "hazsim-vision-cache", version=2)
    cache_file("vision_is_a_language_cache.h5", "hazsim-language-cache")
    cache_file("language_version_0.h5", "hazsim-language-cache", version=0)
    cache_file("language_is_a_dataset.h5", "hazsim-dataset")
    with h5py.File(os.path.join(HERE, "caches", "vision_no_filetype.h5"), "w") as f:
        f.create_group("images")
    with open(os.path.join(HERE, "caches", "vision_version_2.h5"), "rb") as stream:
        whole = stream.read()
    with open(os.path.join(HERE, "caches", "language_truncated.h5"), "wb") as stream:
        stream.write(whole[: len(whole) // 3])
    with open(os.path.join(HERE, "caches", "vision_binary_junk.h5"), "wb") as stream:
        stream.write(bytes(range(256)) * 4)


if __name__ == "__main__":
    pickles()
    datasets()
    caches()
