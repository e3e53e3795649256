"""The synthetic drive made segment by segment: the same as whole, bounded, ISO 8608 still.

- The roughness of :class:`~activecab.excitation.terrain.Roughness` against the inverse FFT
  of the whole record at the drive's fine step (the synthesis before segments): within
  1e-12 of the track's r.m.s.
- Tracks, drive (its horizontal motion too) and a run on the drive: bit for bit the same
  whatever the segments.
- What the drive holds does not grow with the duration (array sizes, not timings).
"""

import numpy as np
import pytest
from scipy import signal

from activecab.excitation import build, forest_drive
from activecab.excitation.machine import ForwarderDrive, wheel_x
from activecab.excitation.motion import LowerFrameMotion, MotionSource
from activecab.excitation.terrain import (Roughness, coherence, displacement_psd, gd_n0_of,
                                          tracks)
from activecab.params import default
from activecab.params.schema import Terrain

P = default("cabin")
SMOOTH = dict(stone_density=0.0, stump_density=0.0)


def _whole_record_roughness(length, ds, gd, waviness, n_min, n_max, width, decay, seed):
    """The synthesis before segments: one inverse FFT of the whole record at ``ds``."""
    rng = np.random.default_rng(seed)
    n_out = int(round(length / ds)) + 1
    n_fft = max(n_out, int(np.ceil(2.0 / (n_min * ds))))
    n_fft += n_fft % 2
    n = np.fft.rfftfreq(n_fft, ds)
    amp = np.sqrt(displacement_psd(n, gd, waviness, n_min, n_max) * n[1] / 4.0) * n_fft
    amp[-1] = 0.0
    z1 = rng.standard_normal((2, n.size))
    z2 = rng.standard_normal((2, n.size))
    x1 = amp * (z1[0] + 1j * z1[1])
    x2 = amp * (z2[0] + 1j * z2[1])
    gam = coherence(n, width, decay)
    xr = gam * x1 + np.sqrt(1.0 - gam**2) * x2
    return np.vstack([np.fft.irfft(x1, n_fft)[:n_out], np.fft.irfft(xr, n_fft)[:n_out]])


@pytest.mark.parametrize("length, ds", [(60.0, 0.0005), (300.0, 0.01), (200.0, 0.05)])
def test_roughness_equals_the_whole_record_synthesis(length, ds):
    """Coarse grid, FIR and Lagrange stages within 1e-12 of the r.m.s. of the inverse FFT
    at ``ds`` (exactly equal where the coarse grid is the fine one, ds = 0.05 m)."""
    t = Terrain()
    gd = gd_n0_of(t)
    n_max = min(t.n_max, 0.5 / ds)
    args = (length, ds, gd, t.waviness, t.n_min, n_max, 2.3, t.coherence_decay)
    ref = _whole_record_roughness(*args, seed=7)
    r = Roughness(*args, np.random.default_rng(7))
    out = r.at(0, r.n_samples)
    assert out.shape == ref.shape
    err = np.max(np.abs(out - ref)) / np.std(ref)
    if r.n_c == r.n_fft:
        assert err == 0.0
    else:
        assert r.n_c < r.n_fft and err < 1e-12


def test_roughness_psd_matches_iso8608_on_the_drive_grid():
    """Welch PSD of tracks made through the coarse grid (ds = 2 mm, n_c = n_fft / 6)
    within 12 % of Gd(n) in every octave 0.04-8 cycles/m, and the coherence as designed."""
    terrain = Terrain(roughness_class="C", **SMOOTH)
    ds, length, fs = 0.002, 3000.0, 500.0
    pll, prr, plr = [], [], []
    for seed in (21, 22, 23, 24):
        tr = tracks(terrain, 2.3, length, ds, seed, flat_start=0.0)
        assert tr.roughness.n_c * 5 < tr.roughness.n_fft
        g = tr.ground(0, tr.n_samples)
        n, a = signal.welch(g[0], fs=fs, nperseg=40960)
        _, b = signal.welch(g[1], fs=fs, nperseg=40960)
        _, c = signal.csd(g[0], g[1], fs=fs, nperseg=40960)
        pll.append(a), prr.append(b), plr.append(c)
    pxx = 0.5 * (np.mean(pll, axis=0) + np.mean(prr, axis=0))
    target = displacement_psd(n, gd_n0_of(terrain), terrain.waviness, terrain.n_min,
                              terrain.n_max)
    edges = 0.04 * 2.0 ** np.arange(0, 8)
    for lo, hi in zip(edges, edges[1:]):
        band = (n >= lo) & (n < hi)
        assert np.mean(pxx[band]) == pytest.approx(np.mean(target[band]), rel=0.12), lo
    band = (n >= 0.1) & (n < 0.2)
    coh = np.abs(np.mean(plr, axis=0)[band].sum()) ** 2 / (
        np.mean(pll, axis=0)[band].sum() * np.mean(prr, axis=0)[band].sum())
    assert coh == pytest.approx(np.mean(coherence(n[band], 2.3, 1.0) ** 2), abs=0.05)


def test_tracks_any_segments_are_the_whole_tracks_bit_for_bit():
    """Roughness, ramp and obstacles per segment: the same samples as all at once."""
    tr = tracks(Terrain(stone_density=0.5, stump_density=0.2), 2.3, 40.0, 0.0005, 3,
                flat_start=6.0)
    whole = tr.profiles()
    assert whole.obstacles.size > 10
    for step in (997, 20000):
        parts = np.concatenate([tr.ground(i, min(i + step, tr.n_samples))
                                for i in range(0, tr.n_samples, step)], axis=1)
        assert np.array_equal(parts, np.vstack([whole.left, whole.right]))


def _drive(duration=30.0, block=8192, seed=2):
    xw = wheel_x(P)
    ml = float(xw.max() - xw.min())
    ds = 0.0005
    length = ml + 1.0 * (10.0 + duration) + 4 * ds + 1.0
    tr = tracks(P.terrain, P.forwarder.track_width, length, ds, seed, flat_start=ml + 2.0)
    return ForwarderDrive(P, tr, 1.0, duration, 0.001, 10.0, block=block)


def test_drive_is_the_same_bit_for_bit_whatever_the_blocks_and_segments():
    """Two block lengths, three segmentations and the whole record: identical samples;
    and the whole is what ``build`` gives (one code path)."""
    a = _drive(block=8192)
    b = _drive(block=1500)
    whole = a.whole()
    assert isinstance(a, MotionSource) and isinstance(whole, MotionSource)
    assert whole.n_samples == a.n_samples == 30001 and whole.duration == a.duration == 30.0
    for drive, step in ((a, 777), (b, 5000), (b, 30001)):
        segs = [drive.segment(i, i + step) for i in range(0, drive.n_samples, step)]
        for attr in ("t", "position", "velocity", "acceleration", "horizontal_position",
                     "horizontal_velocity", "horizontal_acceleration"):
            got = np.concatenate([getattr(s, attr) for s in segs])
            assert np.array_equal(got, getattr(whole, attr)), (step, attr)
    assert np.array_equal(b.whole().acceleration, whole.acceleration)
    assert np.array_equal(b.whole().horizontal_acceleration, whole.horizontal_acceleration)
    assert whole.has_horizontal and np.std(whole.horizontal_acceleration[:, 1]) > 0.1
    assert a.liftoff_fraction == b.liftoff_fraction == whole.meta["liftoff_fraction"]
    built = build(P, duration=30.0, seed=2)
    assert isinstance(built, LowerFrameMotion)
    assert np.array_equal(built.position, whole.position)
    source = build(P, duration=30.0, seed=2, whole=False)
    assert isinstance(source, ForwarderDrive)
    assert np.array_equal(source.segment(12345, 12400).velocity,
                          whole.velocity[12345:12400])
    assert np.array_equal(source.segment(12345, 12400).horizontal_velocity,
                          whole.horizontal_velocity[12345:12400])
    assert np.array_equal(built.horizontal_position, whole.horizontal_position)
    # asked again from the start (a second variant), the drive is made again, the same
    assert np.array_equal(a.segment(0, 10).position, whole.position[:10])


def test_drive_holds_a_segment_not_the_record():
    """Over a drive of 20 blocks: the largest stretch of track the drive asks the tracks
    for, the samples it keeps and its running sums stay at a block and the machine's
    length, whatever the duration; the coarse roughness grid is 1/25 of the record."""
    drive = _drive(duration=150.0, block=4096)
    tr = drive.tracks
    asked = []
    ground = tr.ground
    tr.ground = lambda i0, i1: asked.append(i1 - i0) or ground(i0, i1)
    kept = []
    for i in range(0, drive.n_samples, 2500):
        drive.segment(i, i + 2600)
        kept.append(sum(rows.shape[0] for _, rows in drive._kept))
        kept.append(drive._pass.env.c.shape[1])
    ds = tr.ds
    machine = float(wheel_x(P).max() - wheel_x(P).min())
    block_track = int((drive.block * 0.001 * drive.speed + machine) / ds) + 2000
    assert max(asked) <= block_track < tr.n_samples / 5
    assert max(kept) <= drive._retain + 2 * drive.block
    assert 25 * tr.roughness.n_c <= tr.roughness.n_fft
    assert drive.liftoff_fraction is not None


def test_a_run_on_the_drive_equals_a_run_on_the_whole_motion():
    """The cascade reads the drive a segment per compiled call: the same log bit for bit
    as on the whole record, each call's drive a chunk long."""
    from activecab.simulation.cascade import Cascade, Settings

    source = forest_drive(P, duration=12.0, seed=5, settle=2.0, whole=False)
    whole = source.whole()
    sizes = []

    class Counting:
        def __getattr__(self, name):
            return getattr(source, name)

        def segment(self, i0, i1):
            sizes.append(i1 - i0)
            return source.segment(i0, i1)

    settings = Settings(settle_s=0.5)
    counted = Counting()
    a = Cascade(P, counted, "passive", settings=settings).run(chunk_s=2.0).result()
    b = Cascade(P, whole, "passive", settings=settings).run(chunk_s=2.0).result()
    for name in ("z_e", "phi", "theta", "x_cyl", "z_l", "phi_l_dot", "z_l_ddot"):
        assert np.array_equal(a[name], b[name]), name
    assert max(sizes) <= 2.0 / 0.001 + 6
    assert a.attrs["excitation"] == b.attrs["excitation"] == whole.label


def test_preview_reads_ahead_across_segments():
    """The MPC's perfect preview on the drive equals that on the whole motion, over a
    horizon that crosses the drive's blocks."""
    from activecab.control.preview import PerfectPreview

    drive = _drive(duration=20.0, block=1000)
    whole = drive.whole()
    on_drive, on_whole = PerfectPreview(drive), PerfectPreview(whole)
    for t0 in (0.0, 0.98, 1.96, 7.5, 19.9, 19.99):
        assert np.array_equal(on_drive.sequence(t0, 0.02, 30),
                              on_whole.sequence(t0, 0.02, 30)), t0
