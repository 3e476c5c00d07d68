#!/usr/bin/env python3
"""samples/minimal_c/mien_ctypes.py — the C API (mien/mien.h) from Python through
ctypes, with no build step: load libmien.so, open a bank file, make one agent,
express anger three times and print the weights after each second of playing, in
the same text as main.c (tests/capi checks both against the C++ API).

    python3 mien_ctypes.py --lib path/to/libmien.so BANK.mienbank [SEED]

The classes below bind the part of the API this needs; every other function in
mien.h binds the same way (argtypes/restype from its declaration).
"""
import argparse
import ctypes
import sys

ABI_VERSION = 2  # MIEN_ABI_VERSION of the mien.h these bindings follow
ANGER = 3        # mien_emotion values
OK = 0


class Error(ctypes.Structure):
    _fields_ = [("code", ctypes.c_int), ("message", ctypes.c_char * 192)]


class LivelinessOptions(ctypes.Structure):
    _fields_ = [("enabled", ctypes.c_int32)] + [(n, ctypes.c_float) for n in (
        "blink", "gaze", "breathing", "head_motion", "stillness", "breaths_per_minute",
        "eye_yaw_degrees", "eye_pitch_degrees", "head_yaw_degrees", "head_pitch_degrees")]


class ExpresserOptions(ctypes.Structure):
    _fields_ = [("seed", ctypes.c_uint64), ("transition_seconds", ctypes.c_float),
                ("after_play", ctypes.c_int), ("relax_seconds", ctypes.c_float),
                ("max_gain", ctypes.c_float), ("rating_preference", ctypes.c_float),
                ("intensity_width", ctypes.c_float), ("liveliness", LivelinessOptions)]


class ExpressResult(ctypes.Structure):
    _fields_ = [("status", ctypes.c_int), ("emotion", ctypes.c_int), ("variant", ctypes.c_int32)]


class MienError(RuntimeError):
    pass


def load(path):
    """The shared library with the signatures of the functions used here."""
    lib = ctypes.CDLL(path)
    p, size, f = ctypes.c_void_p, ctypes.c_size_t, ctypes.c_float
    sigs = {
        "mien_abi_version": ([], ctypes.c_uint32),
        "mien_version": ([], ctypes.c_char_p),
        "mien_status_name": ([ctypes.c_int], ctypes.c_char_p),
        "mien_bank_open": ([p, size, ctypes.POINTER(p), ctypes.POINTER(Error)], ctypes.c_int),
        "mien_bank_close": ([p], None),
        "mien_bank_control_count": ([p], size),
        "mien_bank_control_name": ([p, size, ctypes.c_char_p, size], size),
        "mien_bank_variant_count": ([p, ctypes.c_int, ctypes.POINTER(size)], ctypes.c_int),
        "mien_expresser_options_init": ([ctypes.POINTER(ExpresserOptions)], None),
        "mien_expresser_create": ([p, ctypes.POINTER(ExpresserOptions), ctypes.POINTER(p),
                                   ctypes.POINTER(Error)], ctypes.c_int),
        "mien_expresser_destroy": ([p], None),
        "mien_express": ([p, ctypes.c_int, f], ExpressResult),
        "mien_update": ([p, f], None),
        "mien_weights": ([p, ctypes.POINTER(f), size], size),
    }
    for name, (args, res) in sigs.items():
        fn = getattr(lib, name)
        fn.argtypes, fn.restype = args, res
    if lib.mien_abi_version() != ABI_VERSION:
        raise MienError(f"{path} is mien ABI {lib.mien_abi_version()}; these bindings are ABI {ABI_VERSION}")
    return lib


class Bank:
    """A bank opened from a file's bytes; the bytes live as long as the Bank."""

    def __init__(self, lib, path):
        self.lib = lib
        with open(path, "rb") as fh:
            data = fh.read()
        # ctypes buffers are malloc'd: aligned for the bank, and kept alive here.
        self._bytes = ctypes.create_string_buffer(data, len(data))
        self.handle = ctypes.c_void_p()
        err = Error()
        if lib.mien_bank_open(self._bytes, len(data), ctypes.byref(self.handle), ctypes.byref(err)) != OK:
            raise MienError(f"{path}: {err.message.decode()} ({lib.mien_status_name(err.code).decode()})")
        self.controls = []
        for i in range(lib.mien_bank_control_count(self.handle)):
            buf = ctypes.create_string_buffer(64)
            lib.mien_bank_control_name(self.handle, i, buf, len(buf))
            self.controls.append(buf.value.decode())

    def variant_count(self, emotion):
        n = ctypes.c_size_t()
        status = self.lib.mien_bank_variant_count(self.handle, emotion, ctypes.byref(n))
        if status != OK:
            raise MienError(f"no such emotion {emotion} ({self.lib.mien_status_name(status).decode()})")
        return n.value

    def close(self):
        if self.handle:
            self.lib.mien_bank_close(self.handle)
            self.handle = ctypes.c_void_p()


class Expresser:
    def __init__(self, bank, seed):
        self.lib, self.bank = bank.lib, bank
        opts = ExpresserOptions()
        self.lib.mien_expresser_options_init(ctypes.byref(opts))
        opts.seed = seed
        self.handle = ctypes.c_void_p()
        err = Error()
        if self.lib.mien_expresser_create(bank.handle, ctypes.byref(opts), ctypes.byref(self.handle),
                                          ctypes.byref(err)) != OK:
            raise MienError(err.message.decode())
        self._weights = (ctypes.c_float * len(bank.controls))()

    def express(self, emotion, intensity):
        return self.lib.mien_express(self.handle, emotion, intensity)

    def update(self, dt):
        self.lib.mien_update(self.handle, dt)

    def weights(self):
        self.lib.mien_weights(self.handle, self._weights, len(self._weights))
        return list(self._weights)

    def destroy(self):
        if self.handle:
            self.lib.mien_expresser_destroy(self.handle)
            self.handle = ctypes.c_void_p()


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lib", required=True, help="path to libmien.so (built with MIEN_SHARED=ON)")
    ap.add_argument("bank")
    ap.add_argument("seed", nargs="?", type=int, default=7)
    a = ap.parse_args(argv)
    try:
        lib = load(a.lib)
        bank = Bank(lib, a.bank)
    except (OSError, MienError) as e:
        print(f"mien_ctypes: {e}", file=sys.stderr)
        return 1
    face = Expresser(bank, a.seed)
    print(f"mien {lib.mien_version().decode()} (ABI {lib.mien_abi_version()}): {len(bank.controls)} controls, "
          f"{bank.variant_count(ANGER)} anger variants, seed {a.seed}")
    dt = ctypes.c_float(1.0 / 60.0).value  # the float C computes for 1.0f / 60.0f
    for take in (1, 2, 3):
        r = face.express(ANGER, 0.8)
        for _ in range(60):
            face.update(dt)
        print(f"anger #{take}: variant {r.variant}")
        for name, w in zip(bank.controls, face.weights()):
            print(f"  {name} {w:.9g}")
    face.destroy()
    bank.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
