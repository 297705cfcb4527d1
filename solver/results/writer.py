"""Writing a results file while the run goes on (layout in solver.results.layout).

The file is written in place, not through a temporary file: an interrupted run must leave
what it has computed readable, so the datasets grow by appending and the file is flushed
every few output samples; the ``status`` attribute says whether the run completed.

A run killed outright (SIGKILL, a crash, a lost machine) cannot set its status: the file
says who writes it (``writer``: host, process id and the process's start time), so that a
reader finding ``running`` can tell whether that process still exists (`writer_alive`).
"""

import json
import os
import socket

import h5py
import numpy as np

from flexwheelset import __version__
from solver.results.layout import (ELASTIC_FIELDS, PATCH_FIELDS, SCHEMA, TOTAL_FIELDS, VERSION,
                                   elastic_columns, elastic_shape, patch_index)


def process_start(pid: int):
    """Start time of process ``pid`` in clock ticks since boot (Linux /proc), None when
    unknown; with the pid it names one process even after the pid is reused."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as stream:
            return int(stream.read().rsplit(")", 1)[1].split()[19])
    except (OSError, IndexError, ValueError):
        return None


def writer_identity() -> dict:
    """The writing process: {"host", "pid", "start"} (see `writer_alive`)."""
    pid = os.getpid()
    return {"host": socket.gethostname(), "pid": pid, "start": process_start(pid)}


def writer_alive(identity: dict):
    """Whether the process ``identity`` (`writer_identity`) still runs: True or False on
    the host that wrote it, None (unknown) on another host."""
    if identity.get("host") != socket.gethostname():
        return None
    pid = identity.get("pid")
    if not isinstance(pid, int) or pid <= 0:  # 0 and negative pids name process groups
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process with that pid
        pass
    except (OverflowError, OSError):
        return False
    start = identity.get("start")
    return start is None or process_start(pid) in (None, start)


def _write_rows(dataset, start, values):
    """dataset[start:start + len(values)] = values, through HDF5's own selection: h5py's
    slicing costs more than the write itself for the small blocks of a flush (about 200
    datasets every flush)."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    file_space = dataset.id.get_space()
    file_space.select_hyperslab((start, *(0,) * (values.ndim - 1)), values.shape)
    dataset.id.write(h5py.h5s.create_simple(values.shape), file_space, values)


class ResultWriter:
    """Append output samples of a run to an HDF5 file.

    path: the results file (replaced); wheel_names: "1L", "1R", ...; coordinate_names: one
    per coordinate; n_patches: patches per wheel; case: dict with "given" and "resolved"
    (solver.case.resolved_case_dict); setup: JSON-safe facts of the run; irregularities:
    the sampled table (9, m) and its description; flexible: the wheelsets are flexible
    (their elastic state at the contact is written, solver.results.layout.ELASTIC_FIELDS);
    rail_coordinates: per wheel the indices of its rail's lateral and vertical displacement
    among the coordinates (co-running track), None on rigid rails.
    """

    def __init__(self, path, wheel_names, coordinate_names, n_patches, case, setup,
                 irregularity_table, irregularity_description, flexible=False,
                 rail_coordinates=None):
        self.path = str(path)
        self.file = h5py.File(self.path, "w")
        f = self.file
        f.attrs["schema"] = SCHEMA
        f.attrs["version"] = VERSION
        f.attrs["solver_version"] = __version__
        f.attrs["status"] = "running"
        f.attrs["message"] = ""
        f.attrs["writer"] = json.dumps(writer_identity())
        group = f.create_group("case")
        group.attrs["given"] = json.dumps(case.get("given", {}))
        group.attrs["resolved"] = json.dumps(case)
        group.attrs["setup"] = json.dumps(setup)
        track = f.create_group("track")
        track.create_dataset("irregularities", data=irregularity_table)
        track.attrs["description"] = json.dumps(irregularity_description)
        self.wheel_names = list(wheel_names)
        self.flexible = flexible
        self.rail_coordinates = rail_coordinates
        n_coord = len(coordinate_names)
        self._grow = {"time": f.create_dataset("time", (0,), maxshape=(None,), chunks=(1024,),
                                               dtype="f8")}
        for name in self.wheel_names:
            wheel = f.create_group(f"wheels/{name}")
            for field, (_, unit) in PATCH_FIELDS.items():
                ds = wheel.create_dataset(field, (0, n_patches), maxshape=(None, n_patches),
                                          dtype="f8",
                                          chunks=(1024, n_patches))
                ds.attrs["unit"] = unit
                self._grow[f"wheels/{name}/{field}"] = ds
            for field in TOTAL_FIELDS:
                ds = wheel.create_dataset(f"total/{field}", (0,), maxshape=(None,), dtype="f8",
                                          chunks=(1024,))
                self._grow[f"wheels/{name}/total/{field}"] = ds
            for field, (*_, unit) in (ELASTIC_FIELDS.items() if flexible else ()):
                shape = elastic_shape(field)
                ds = wheel.create_dataset(f"elastic/{field}", (0, *shape),
                                          maxshape=(None, *shape), dtype="f8",
                                          chunks=(1024, *shape))
                ds.attrs["unit"] = unit
                self._grow[f"wheels/{name}/elastic/{field}"] = ds
            if rail_coordinates is not None:
                ds = wheel.create_dataset("rail/displacement_m", (0, 2), maxshape=(None, 2),
                                          dtype="f8", chunks=(1024, 2))
                ds.attrs["unit"] = "m"
                ds.attrs["columns"] = json.dumps(["lateral", "vertical"])
                self._grow[f"wheels/{name}/rail/displacement_m"] = ds
        for field in ("coordinates", "velocities"):
            ds = f.create_dataset(f"bodies/{field}", (0, n_coord), maxshape=(None, n_coord),
                                  chunks=(256, n_coord), dtype="f8")
            ds.attrs["names"] = json.dumps(list(coordinate_names))
            self._grow[f"bodies/{field}"] = ds
        self.events = f.create_dataset("events", (0, 3), maxshape=(None, 3), chunks=(64, 3),
                                       dtype="f8")
        self.n = 0
        self._buffer = []
        self.file.flush()

    def append(self, time, contact_out, q, v, elastic=None):
        """Add one output sample (kept in memory until the next `flush`).

        time: s; contact_out: float64[n_wheelsets, 2, MAX_PATCHES, N_FIELDS] (kernel rows);
        q, v: coordinates and velocities; elastic: float64[n_wheelsets, 2, N_STATE], the
        wheels' elastic state (solver.dynamics.flexible.FlexibleWheels.state; flexible
        wheelsets, ignored otherwise).
        """
        self.append_samples(np.array([time], dtype=float), np.asarray(contact_out)[None],
                            np.asarray(q)[None], np.asarray(v)[None],
                            None if elastic is None else np.asarray(elastic)[None])

    def append_samples(self, times, contact_out, q, v, elastic=None):
        """Add k output samples at once (copied, kept until the next `flush`): the arguments
        of `append` with a leading axis of length k (solver.dynamics.system.Samples)."""
        if len(times):
            self._buffer.append((np.array(times, dtype=float), np.array(contact_out),
                                 np.array(q), np.array(v),
                                 None if elastic is None else np.array(elastic)))

    def flush(self):
        """Write the buffered samples and flush the file to disk."""
        if not self._buffer:
            self.file.flush()
            return
        times = np.concatenate([b[0] for b in self._buffer])
        start, stop = self.n, self.n + len(times)
        # the kernel rows once by column and wheel (1L, 1R, ...): each dataset's block is then
        # contiguous and written as it is, instead of copied out of the rows for every dataset
        n_wheels, n_patches, n_columns = (len(self.wheel_names), *self._buffer[0][1].shape[3:])
        columns = np.empty((n_columns, n_wheels, len(times), n_patches))
        first = 0
        for part in self._buffer:
            k = len(part[0])
            columns[:, :, first:first + k] = part[1].reshape(
                k, n_wheels, n_patches, n_columns).transpose(3, 1, 0, 2)
            first += k
        grow = self._grow
        for ds in grow.values():
            ds.id.set_extent((stop, *ds.shape[1:]))
        _write_rows(grow["time"], start, times)
        active = columns[patch_index("active")] != 0.0
        for w, name in enumerate(self.wheel_names):
            for field in PATCH_FIELDS:
                _write_rows(grow[f"wheels/{name}/{field}"], start, columns[patch_index(field), w])
        for field in TOTAL_FIELDS:
            totals = np.where(active, columns[patch_index(field)], 0.0).sum(axis=2)
            for w, name in enumerate(self.wheel_names):
                _write_rows(grow[f"wheels/{name}/total/{field}"], start, totals[w])
        if self.flexible:
            elastic = np.concatenate([b[4] for b in self._buffer])
            elastic = elastic.reshape(len(times), -1, elastic.shape[-1])
            for w, name in enumerate(self.wheel_names):
                for field in ELASTIC_FIELDS:
                    _write_rows(grow[f"wheels/{name}/elastic/{field}"], start,
                                elastic[:, w, elastic_columns(field)])
        coordinates = np.concatenate([b[2] for b in self._buffer])
        if self.rail_coordinates is not None:
            for name, rail in zip(self.wheel_names, self.rail_coordinates):
                _write_rows(grow[f"wheels/{name}/rail/displacement_m"], start,
                            coordinates[:, rail])
        _write_rows(grow["bodies/coordinates"], start, coordinates)
        _write_rows(grow["bodies/velocities"], start,
                    np.concatenate([b[3] for b in self._buffer]))
        self.n = stop
        self._buffer.clear()
        self.file.flush()

    def set_events(self, events, kinds):
        """Store the events recorded so far (k, 3) and the kind names {code: name}."""
        self.events.resize(len(events), axis=0)
        if len(events):
            self.events[:] = events
        self.events.attrs["kinds"] = json.dumps({str(k): v for k, v in kinds.items()})

    def close(self, status, message=""):
        """Record the final status ("completed", "stopped: ...", "failed: ...") and close."""
        if self.file:
            self.flush()
            self.file.attrs["status"] = status
            self.file.attrs["message"] = message
            self.file.close()
            self.file = None
