#!/usr/bin/env python3
"""Two HDF5 files hold the same groups, datasets (shape, type, every value bit for bit) and
attributes, /timing and the attributes named with --ignore-attribute aside. Exit 1 naming the
first difference."""
import argparse
import sys

import h5py
import numpy as np

IGNORED_GROUPS = ("timing",)


def items(path, ignored_attributes):
    found = {}
    with h5py.File(path, "r") as handle:
        def visit(name, obj):
            if name.split("/")[0] in IGNORED_GROUPS:
                return
            attributes = {k: np.asarray(v) for k, v in obj.attrs.items() if k not in ignored_attributes}
            if isinstance(obj, h5py.Dataset):
                found[name] = ("dataset", obj.dtype.str, obj.shape, np.asarray(obj[()]), attributes)
            else:
                found[name] = ("group", None, None, None, attributes)
        handle.visititems(visit)
        found["/"] = ("group", None, None, None,
                      {k: np.asarray(v) for k, v in handle.attrs.items() if k not in ignored_attributes})
    return found


def same_array(a, b):
    if a.dtype.kind in "fc":
        return a.shape == b.shape and a.tobytes() == b.tobytes()
    return a.shape == b.shape and np.array_equal(a, b)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("first")
    parser.add_argument("second")
    parser.add_argument("--ignore-attribute", action="append", default=[])
    args = parser.parse_args()
    a, b = items(args.first, set(args.ignore_attribute)), items(args.second, set(args.ignore_attribute))
    if sorted(a) != sorted(b):
        print("FAIL: different objects:", sorted(set(a) ^ set(b))[:10])
        return 1
    for name in sorted(a):
        kind, dtype, shape, values, attributes = a[name]
        kind2, dtype2, shape2, values2, attributes2 = b[name]
        if (kind, dtype, shape) != (kind2, dtype2, shape2):
            print(f"FAIL: {name}: {kind} {dtype} {shape} against {kind2} {dtype2} {shape2}")
            return 1
        if values is not None and not same_array(values, values2):
            print(f"FAIL: {name}: values differ")
            return 1
        if sorted(attributes) != sorted(attributes2):
            print(f"FAIL: {name}: attributes {sorted(attributes)} against {sorted(attributes2)}")
            return 1
        for key in attributes:
            if not same_array(attributes[key], attributes2[key]):
                print(f"FAIL: {name}: attribute {key} differs: {attributes[key]} against {attributes2[key]}")
                return 1
    print(f"same: {len(a)} objects of {args.first} and {args.second}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
