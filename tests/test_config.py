"""The card mechanism: one-line errors naming file, table and key; overrides; types; ranges."""
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import given, strategies as st

from formsim.config import ConfigError, apply_overrides, from_dict, load_card, param, parse_override


@dataclass(frozen=True)
class Inner:
    force_kN: float = param(unit="kN", lo=0.0, lo_open=True)
    count: int = param(3, lo=1, hi=10)
    model: str = param("coulomb", choices=("coulomb", "table", "mixed"))


@dataclass(frozen=True)
class Outer:
    KIND = "demo"
    inner: Inner
    grid: tuple[float, ...] = param((1.0, 2.0), lo=0.0)
    label: str = param("x")

    def check(self):
        if any(b <= a for a, b in zip(self.grid, self.grid[1:])):
            yield "grid", "must increase"


def write(tmp_path, text):
    p = tmp_path / "card.toml"
    p.write_text(text)
    return p


def test_valid_card_and_defaults(tmp_path):
    card = load_card(write(tmp_path, 'kind = "demo"\n[inner]\nforce_kN = 10\n'), Outer)
    assert card.inner.force_kN == 10.0 and isinstance(card.inner.force_kN, float)
    assert card.inner.count == 3 and card.grid == (1.0, 2.0)


@pytest.mark.parametrize("text, table, key, words", [
    ('kind = "demo"\n[inner]\nforce_kN = 1\nforse = 2\n', "inner", "forse", "unknown key"),
    ('kind = "demo"\n[inner]\ncount = 2\n', "inner", "force_kN", "missing key"),
    ('kind = "demo"\n[inner]\nforce_kN = "ten"\n', "inner", "force_kN", "expected a number"),
    ('kind = "demo"\n[inner]\nforce_kN = -1\n', "inner", "force_kN", "out of range"),
    ('kind = "demo"\n[inner]\nforce_kN = 1\ncount = 11\n', "inner", "count", "out of range"),
    ('kind = "demo"\n[inner]\nforce_kN = 1\nmodel = "magic"\n', "inner", "model", "choose one of"),
    ('kind = "demo"\ngrid = [1, 3, 2]\n[inner]\nforce_kN = 1\n', "", "grid", "must increase"),
    ('kind = "demo"\n', "inner", "", "missing table"),
    ('kind = "other"\n[inner]\nforce_kN = 1\n', "", "kind", "expected kind"),
])
def test_error_classes_name_table_and_key(tmp_path, text, table, key, words):
    with pytest.raises(ConfigError) as info:
        load_card(write(tmp_path, text), Outer)
    err = info.value
    assert err.table == table and err.key == key and words in err.message
    assert "\n" not in str(err) and "card.toml" in str(err)


def test_missing_file_and_bad_toml(tmp_path):
    with pytest.raises(ConfigError, match="file not found"):
        load_card(tmp_path / "nope.toml", Outer)
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_card(write(tmp_path, "kind = \n"), Outer)


def test_overrides_parse_toml_values_and_create_tables(tmp_path):
    assert parse_override("a.b=17.5") == ("a.b", 17.5)
    assert parse_override("a.b=coulomb") == ("a.b", "coulomb")
    assert parse_override('a.b=[1, 2]') == ("a.b", [1, 2])
    card = load_card(write(tmp_path, 'kind = "demo"\n[inner]\nforce_kN = 1\n'), Outer,
                     ["inner.force_kN=25", "inner.model=mixed"])
    assert card.inner.force_kN == 25.0 and card.inner.model == "mixed"
    with pytest.raises(ConfigError, match="expected key=value"):
        parse_override("novalue")
    with pytest.raises(ConfigError, match="is a value, not a table"):
        apply_overrides({"a": 1}, ["a.b=2"])


@given(st.dictionaries(st.text(min_size=1, max_size=8),
                       st.one_of(st.integers(), st.floats(allow_nan=True), st.text(max_size=5),
                                 st.booleans(), st.lists(st.floats(), max_size=3),
                                 st.dictionaries(st.text(max_size=5), st.integers(), max_size=3)),
                       max_size=5))
def test_fuzz_from_dict_raises_only_config_error(data):
    try:
        from_dict({"inner": data}, Outer, file="fuzz.toml")
    except ConfigError as exc:
        assert "\n" not in str(exc)


def test_cli_bad_card_exit_2_one_line(tmp_path):
    p = write(tmp_path, 'kind = "nonsense"\n')
    proc = subprocess.run([sys.executable, "-m", "formsim", "check", str(p)], capture_output=True,
                          text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert "kind" in proc.stderr and "card.toml" in proc.stderr


def project_copy(tmp_path, name):
    """scenarios/ and models/ of the repository copied to tmp_path/name."""
    import shutil

    from tests.conftest import ROOT

    dst = tmp_path / name
    for sub in ("scenarios", "models"):
        shutil.copytree(Path(ROOT) / sub, dst / sub, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    return dst


def test_inputs_hash_follows_referenced_card_contents_not_paths(tmp_path):
    """inputs_hash: the same for a copied project, different after editing a card two levels
    down (tophat.toml -> tribosystem -> surface card) or after an override."""
    from formsim.config.core import inputs_hash
    from formsim.config.scenario import ScenarioCard

    def h(root, overrides=()):
        path = root / "scenarios" / "tophat.toml"
        return inputs_hash(load_card(path, ScenarioCard, list(overrides)), path.parent)

    a, b = project_copy(tmp_path, "a"), project_copy(tmp_path, "b")
    assert h(a) == h(b)
    assert h(a, ["process.blankholder_force_kN=25"]) != h(a)
    surface = b / "models" / "surfaces" / "dc06_edt_calibrated.toml"   # the default card's sheet
    text = surface.read_text()
    surface.write_text(text + "\n# a comment changes nothing\n")
    assert h(b) == h(a)
    surface.write_text(text.replace("seed = 1", "seed = 7"))
    assert h(b) != h(a)
    material = b / "models" / "dc06.toml"
    surface.write_text(text)
    assert h(b) == h(a)
    material.write_text(material.read_text().replace("101.47", "101.48"))
    assert h(b) != h(a)
