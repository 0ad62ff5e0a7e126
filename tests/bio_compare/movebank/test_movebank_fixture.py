"""The committed Movebank fixture is what its generator writes."""

from __future__ import annotations

import gzip

from movebank_tracks import FIXTURE, generate


def test_the_committed_fixture_is_the_generators_output() -> None:
    text, _ = generate()
    assert gzip.decompress(FIXTURE.read_bytes()).decode() == text
