"""Where the bird aircraft files live: written once per content into a cache directory laid out
as JSBSim's root (``aircraft/<name>/<name>.xml``), so JSBSim loads them as it loads its own."""

from __future__ import annotations

import hashlib
import os
import tempfile
from functools import cache
from pathlib import Path

from soaring_sim.jsbsim.birds.spec import bird_spec
from soaring_sim.jsbsim.birds.template import aircraft_xml_text


def cache_root() -> Path:
    """``$XDG_CACHE_HOME/soaring/jsbsim`` (default ``~/.cache``); ``bird_root`` falls back to
    the temporary directory when it cannot be written."""
    base = Path(os.environ.get('XDG_CACHE_HOME') or Path.home() / '.cache')
    return base / 'soaring' / 'jsbsim'


@cache
def bird_root(name: str) -> Path:
    """The JSBSim root that holds bird aircraft ``name``'s file, written if missing."""
    text = aircraft_xml_text(bird_spec(name))
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    for base in (cache_root(), Path(tempfile.gettempdir()) / 'soaring-jsbsim'):
        root = base / digest
        path = root / 'aircraft' / name / f'{name}.xml'
        try:
            if not path.is_file() or path.read_text() != text:
                path.parent.mkdir(parents=True, exist_ok=True)
                partial = path.with_suffix(f'.{os.getpid()}.tmp')
                partial.write_text(text)
                partial.replace(path)  # atomic: parallel processes never read half a file
            return root
        except OSError:
            continue
    raise ValueError(f'cannot write the JSBSim file of {name!r} under {cache_root()} or the '
                     'temporary directory')
