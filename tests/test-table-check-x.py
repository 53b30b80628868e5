#!/usr/bin/env python3
"""Open the HDF5 export of a table with extra axes with h5py and xarray
(netCDF4 engine): named dimensions, the extra axes as coordinate variables
(dimension scales), no phony dimensions.  Prints "DIMS <dims of the first
channel>", then "V <name> <%.17g values in C order>" for every coordinate and
channel, for tests/test-table-check-x.c to compare.  Exits 1 with a message
on the first violated expectation."""
import sys

import h5py
import xarray as xr


def s(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def need(cond, what):
    if not cond:
        print(f"test-table-check-x.py: {what}", file=sys.stderr)
        sys.exit(1)


def main(path):
    with h5py.File(path, "r") as f:
        need(s(f.attrs["Conventions"]).startswith("CF-"), "no Conventions attribute")
        names = [n for n in f["/"] if isinstance(f[n], h5py.Dataset) and f[n].ndim > 1]
        need(names, "no channel datasets")
        axes = [d[0].name.lstrip("/") for d in f[names[0]].dims]
        need(len(axes) == f[names[0]].ndim and axes[-2:] == ["elevation_deg", "azimuth_deg"],
             f"dimension scales {axes}")
        for ax in axes:
            need(s(f[ax].attrs["CLASS"]) == "DIMENSION_SCALE", f"{ax} is not a dimension scale")
            need(s(f[ax].attrs["units"]), f"{ax} has no units")
            need(s(f[ax].attrs["long_name"]), f"{ax} has no long_name")
        order = s(f.attrs["payload_order"])
        need(order == "<channel>" + "".join(f"[{a}]" for a in axes), f"payload_order {order}")
    ds = xr.open_dataset(path, engine="netcdf4")
    need(not any(d.startswith("phony_dim") for d in ds.dims), f"phony dimensions {list(ds.dims)}")
    need(set(ds.coords) >= set(axes), f"coordinates {list(ds.coords)}")
    need(list(ds.data_vars) == names, f"variables {list(ds.data_vars)} not in file order {names}")
    for n in names:
        need(ds[n].dims == tuple(axes), f"{n} dims {ds[n].dims}")
    print("DIMS", " ".join(axes))
    for c in axes:
        print("V", c, " ".join(f"{x:.17g}" for x in ds[c].values))
    for n in names:
        print("V", n, " ".join(f"{x:.17g}" for x in ds[n].values.ravel()))


if __name__ == "__main__":
    main(sys.argv[1])
