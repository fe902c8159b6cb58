#!/usr/bin/python3
"""Writes the roughness fixtures in test/data/roughness/: road profiles made by an independent route
(numpy's random generator, white noise filtered in the frequency domain), for the estimator's tests
(test/core/road_psd_test.cpp). The C++ generator is not involved, so these check the estimator
against a second implementation of the PSD definitions.

Usage: /usr/bin/python3 scripts/make_roughness_fixtures.py   (from the package root)
"""
import math
import os

import numpy as np

OMEGA0 = 1.0 / (2.0 * math.pi)  # paper's reference frequency [cycle/m]
N0 = 0.1                        # ISO 8608 reference frequency [cycle/m]


def paper_psd(n, s0_m3):
    """Two-slope PSD of the paper, N1 = 2 below Omega0, N2 = 1.5 above [m^3]."""
    return np.where(n <= OMEGA0, s0_m3 * (n / OMEGA0) ** -2.0, s0_m3 * (n / OMEGA0) ** -1.5)


def iso_psd(n, gd_m3):
    """ISO 8608:2016 single slope w = 2 [m^3]."""
    return gd_m3 * (n / N0) ** -2.0


def filtered_noise(psd, length_m, ds_m, rng, min_frequency_cpm=0.01):
    """White noise w (unit variance) filtered by sqrt(G / (2 ds)) in the frequency domain: the
    one-sided PSD of the result is G, since E|W_k|^2 = M and the periodogram is 2 ds |Z_k|^2 / M."""
    samples = int(round(length_m / ds_m)) + 1
    m = 4 * samples  # long noise record, cropped: the periodic wrap-around falls outside the profile
    noise = rng.standard_normal(m)
    spectrum = np.fft.rfft(noise)
    f = np.fft.rfftfreq(m, d=ds_m)
    gain = np.zeros_like(f)
    band = f >= min_frequency_cpm
    gain[band] = np.sqrt(psd(f[band]) / (2.0 * ds_m))
    return np.fft.irfft(spectrum * gain, n=m)[:samples]


def write(path, header_note, ds_m, left, right):
    s = np.arange(len(left)) * ds_m
    with open(path, "w") as out:
        out.write("# " + header_note + "\n")
        out.write("s,z_left,z_right\n")
        for si, zl, zr in zip(s, left, right):
            out.write("%.4f,%.7g,%.7g\n" % (si, zl, zr))


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    folder = os.path.join(root, "test", "data", "roughness")
    os.makedirs(folder, exist_ok=True)
    length_m, ds_m = 100.0, 0.05
    cases = [
        ("numpy_paper_s0_256.csv", "paper", 256.0, 11),
        ("numpy_paper_s0_4096.csv", "paper", 4096.0, 12),
        ("numpy_iso_gd_1024.csv", "iso", 1024.0, 13),
    ]
    for name, kind, value_micro, seed in cases:
        rng = np.random.default_rng(seed)
        if kind == "paper":
            psd = lambda n, v=value_micro: paper_psd(n, v * 1e-6)
            note = "paper two-slope PSD, S(Omega0) = %g e-6 m^3" % value_micro
        else:
            psd = lambda n, v=value_micro: iso_psd(n, v * 1e-6)
            note = "ISO 8608 PSD, Gd(n0 = 0.1) = %g e-6 m^3, w = 2" % value_micro
        left = filtered_noise(psd, length_m, ds_m, rng)
        right = filtered_noise(psd, length_m, ds_m, rng)  # independent tracks
        write(os.path.join(folder, name),
              "%s; %g m at ds %g m, independent tracks, numpy default_rng(%d); "
              "made by scripts/make_roughness_fixtures.py" % (note, length_m, ds_m, seed),
              ds_m, left, right)
        print("wrote", name)


if __name__ == "__main__":
    main()
