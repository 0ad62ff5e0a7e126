"""A Movebank-format CSV of tracks flown by a known kinematic model in a known wind, and the
true V_g, V_wf, V_a and VW_ref of every step (the fixture of the Movebank reader's tests).

The model, written here independently of bio_compare: each bird flies legs of steps at a
constant air velocity (airspeed and compass heading drawn per step); the wind of a leg blows
toward a fixed direction at a fixed speed at the annotation's height, scaled by the log law
W(z) = W(h) ln(z/h0)/ln(h/h0) typed here; the ground velocity is the air velocity plus the
leeway, 0.51 times the wind at 5 m in the wind's direction. Positions advance on the WGS84
ellipsoid by its radii of curvature at the middle of each step (a hand formula, where the reader
uses pyproj's geodesic). Between legs a bird sits on the water (drifting at 0.6 m/s, labelled
'sitting' for the first bird only) or the logger pauses (a gap). The file then gets what real
exports have: duplicated fixes, a fix out of time order, a fix marked as an outlier
(visible false), one without a position, one without wind, and one column spelled with '.'.

    python tests/bio_compare/movebank/movebank_tracks.py OUT.csv.gz   # writes the fixture
"""

from __future__ import annotations

import gzip
import io
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

A_M = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)
COLONY_DEG = (-38.05, -54.01)
"""Bird Island, South Georgia (lon, lat), where Richardson et al.'s albatrosses breed."""
H0_M, Z_REF_M, LEEWAY, LEEWAY_AT_M = 0.03, 10.0, 0.51, 5.0
SITTING_MPS = 0.6
EPOCH_S = 1_199_145_600  # 2008-01-01T00:00:00Z
FIXTURE = Path(__file__).resolve().parents[2] / 'fixtures' / 'movebank' / 'albatross_tracks.csv.gz'


def log_law(speed_mps: float, from_m: float, to_m: float, h0_m: float = H0_M) -> float:
    """The wind at ``to_m`` of a log profile with ``speed_mps`` at ``from_m``."""
    return speed_mps * math.log(to_m / h0_m) / math.log(from_m / h0_m)


@dataclass
class Truth:
    """Per step of every track (in file order of the kept fixes): what the step is
    ('flight', 'sitting', 'gap', 'no wind') and, for flight, its true quantities."""

    rows: list[dict] = field(default_factory=list)
    drops: dict[str, int] = field(default_factory=dict)

    def flight(self) -> list[dict]:
        return [r for r in self.rows if r['kind'] == 'flight']


def _advance(lon: float, lat: float, east_m: float, north_m: float) -> tuple[float, float]:
    """The position ``east_m``, ``north_m`` away, by the radii of curvature at the middle."""
    mid = math.radians(lat) + 0.5 * north_m / A_M
    for _ in range(3):
        w = math.sqrt(1.0 - E2 * math.sin(mid) ** 2)
        meridian, normal = A_M * (1.0 - E2) / w ** 3, A_M / w
        dlat = north_m / meridian
        mid = math.radians(lat) + 0.5 * dlat
    return lon + math.degrees(east_m / (normal * math.cos(mid))), lat + math.degrees(dlat)


def generate(seed: int = 7, birds: int = 4, legs: int = 5, steps_per_leg: int = 110,
             annotation_height_m: float = 10.0, spoil: bool = True) -> tuple[str, Truth]:
    """The CSV text and the truth (``spoil``: with the faults of real exports; it needs two
    birds or more)."""
    rng = np.random.default_rng(seed)
    wind_name = (f'ECMWF ERA5 SL Wind ({annotation_height_m:g} m above Ground {{}} Component)')
    header = ['event-id', 'visible', 'timestamp', 'location-long', 'location.lat',
              'height-above-msl', 'behavioural-classification', 'individual-taxon-canonical-name',
              'tag-local-identifier', 'individual-local-identifier',
              wind_name.format('U'), wind_name.format('V')]
    rows: list[list[str]] = []
    truth = Truth()
    for bird in range(birds):
        name = f'WAN-{bird + 1:02d}'
        lon, lat = COLONY_DEG[0] + rng.uniform(-0.3, 0.3), COLONY_DEG[1] + rng.uniform(-0.2, 0.2)
        t = EPOCH_S + 3600 * bird
        fixes: list[tuple[float, float, float, float, float, str]] = []
        for leg in range(legs):
            wind10 = rng.uniform(1.5, 17.0)
            toward = rng.uniform(0.0, 2.0 * math.pi)
            wind_h = log_law(wind10, Z_REF_M, annotation_height_m)
            u, v = wind_h * math.sin(toward), wind_h * math.cos(toward)
            leeway = LEEWAY * log_law(wind_h, annotation_height_m, LEEWAY_AT_M)
            fixes.append((t, lon, lat, u, v, 'flying'))
            heading = rng.uniform(0.0, 2.0 * math.pi)
            for _ in range(steps_per_leg):
                dt = float(rng.choice([2, 5, 5, 10]))
                V_a = rng.uniform(10.0, 20.0)
                heading += rng.normal(0.0, 0.6)  # a weaving flight, every direction in time
                air_e, air_n = V_a * math.sin(heading), V_a * math.cos(heading)
                east, north = air_e + leeway * math.sin(toward), air_n + leeway * math.cos(toward)
                lon, lat = _advance(lon, lat, east * dt, north * dt)
                t += dt
                fixes.append((t, lon, lat, u, v, 'flying'))
                along = east * math.sin(toward) + north * math.cos(toward)
                V_g = math.hypot(east, north)
                air_up = -(air_e * math.sin(toward) + air_n * math.cos(toward))
                truth.rows.append({'kind': 'flight', 'individual': name, 'V_g': V_g,
                                   'V_wf': wind10 * along / V_g, 'V_a': V_a,
                                   'VW_ref': wind10, 'upwind': along < 0.0 and air_up > 0.0})
            if leg % 2 == 0:  # a bout on the water, then the next leg
                for _ in range(12):
                    drift = rng.uniform(0.0, 2.0 * math.pi)
                    lon, lat = _advance(lon, lat, SITTING_MPS * 10 * math.sin(drift),
                                        SITTING_MPS * 10 * math.cos(drift))
                    t += 10
                    fixes.append((t, lon, lat, u, v, 'sitting' if bird == 0 else ''))
                    truth.rows.append({'kind': 'sitting', 'individual': name})
            t += 900  # the logger pauses (or the bird rests unseen) before the next leg
            truth.rows.append({'kind': 'gap', 'individual': name})
        truth.rows.pop()  # no step after the last fix
        for ts, x, y, u, v, label in fixes:
            rows.append([str(len(rows) + 1), 'true', _stamp(ts), f'{x:.7f}', f'{y:.7f}',
                         f'{rng.uniform(1, 15):.1f}', label, 'Diomedea exulans', str(900 + bird),
                         name, f'{u:.4f}', f'{v:.4f}'])
    truth.drops = _spoil(rows, truth, rng) if spoil else {}
    out = io.StringIO()
    out.write(','.join(header) + '\n')
    for row in rows:
        out.write(','.join(row) + '\n')
    return out.getvalue(), truth


def _spoil(rows: list[list[str]], truth: Truth, rng: np.random.Generator) -> dict[str, int]:
    """What real exports have, added to the clean rows; the counts each should give."""
    by_bird = [i for i, r in enumerate(rows) if r[9] == 'WAN-02']
    middle = by_bird[len(by_bird) // 3]
    # one fix without wind: the two steps either side of it (flight, mid-leg) lose their wind
    rows[middle][10] = rows[middle][11] = ''
    step = _step_index(rows, truth, middle)
    for k in (step, step + 1):
        truth.rows[k] = {'kind': 'no wind', 'individual': 'WAN-02'}
    extra: list[tuple[int, list[str]]] = []
    for i in rng.choice(len(rows) - 1, size=5, replace=False):
        extra.append((int(i), list(rows[i])))  # an exact duplicate right after its row
    late = list(rows[40])
    late[2] = rows[30][2]  # the clock jumps back: a time already passed, a wrong place
    extra.append((40, late))
    outlier = list(rows[60])
    outlier[1], outlier[3] = 'false', f'{float(outlier[3]) + 1.5:.7f}'
    extra.append((60, outlier))
    lost = list(rows[80])
    lost[3] = lost[4] = ''
    extra.append((80, lost))
    for i, row in sorted(extra, key=lambda item: -item[0]):
        rows.insert(i + 1, row)
    return {'duplicate': 5, 'out of order': 1, 'marked outlier': 1, 'no position': 1}


def _step_index(rows: list[list[str]], truth: Truth, row: int) -> int:
    """The index in ``truth.rows`` of the step that ends at fix ``row`` (the next one starts
    there)."""
    bird = rows[row][9]
    first = next(i for i, r in enumerate(rows) if r[9] == bird)
    birds_before = sorted({r[9] for r in rows[:first]})
    steps_before = sum(1 for r in truth.rows if r['individual'] in birds_before)
    return steps_before + (row - first) - 1


def _stamp(t_s: float) -> str:
    whole = int(t_s)
    frac = int(round((t_s - whole) * 1000))
    return (np.datetime64(whole, 's').astype(str).replace('T', ' ') + f'.{frac:03d}')


def write(path: Path, **kwargs) -> Truth:
    """Write the CSV (gzip if the name ends in .gz, reproducibly) and return the truth."""
    text, truth = generate(**kwargs)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == '.gz':
        with open(path, 'wb') as raw, gzip.GzipFile(fileobj=raw, mode='wb', mtime=0,
                                                    filename='') as handle:
            handle.write(text.encode())
    else:
        path.write_text(text)
    return truth


if __name__ == '__main__':
    if len(sys.argv) != 2 or sys.argv[1] in ('-h', '--help'):
        print(__doc__.strip().splitlines()[-1].strip())
        sys.exit(0 if len(sys.argv) == 2 else 2)
    print(f'wrote {sys.argv[1]}: {len(write(Path(sys.argv[1])).flight())} flight steps')
