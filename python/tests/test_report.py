"""The HTML summary in Jupyter (_repr_html_ of idcal.Calibration and of a run's result): the same
C++ renderer as `idcal report`, with the numbers of the calibration's metrics and of the run's
metrics.json."""
import html.parser
import json

import pytest

import idcal
from conftest import UR10, run_cli


class Spans(html.parser.HTMLParser):
    """The number spans of a fragment: (data-src, data-key, data-value, shown text)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.spans, self._open = [], None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self._open = [a.get("data-src"), a.get("data-key"), a.get("data-value"), ""] if "data-value" in a else None
        if self._open is not None:
            self.spans.append(self._open)

    def handle_endtag(self, tag):
        self._open = None

    def handle_data(self, data):
        if self._open is not None:
            self._open[3] += data


def spans(fragment):
    parser = Spans()
    parser.feed(fragment)
    return {key: (float(value), text) for src, key, value, text in parser.spans if src == "metrics.json"}


def lookup(tree, key):
    for step in key.split("."):
        tree = tree[int(step)] if isinstance(tree, list) else tree[step]
    return tree


def test_calibration_repr_html_shows_its_metrics():
    poses = idcal.load_poses(UR10)
    cal = idcal.calibrate(poses, model="mcpc", robot="ur10")
    fragment = cal._repr_html_()
    assert fragment.startswith('<div class="idcal-summary" data-kind="calibration">')
    assert "<script" not in fragment
    metrics = cal.metrics()
    found = spans(fragment)
    for key in ["train.mean_mm", "nominal_train.mean_mm", "train.n", "identifiability.rank",
                "identifiability.condition_number"]:
        assert key in found, key
    for key, (value, text) in found.items():
        assert value == lookup(metrics, key), key
    assert found["train.mean_mm"][1] == f"{metrics['train']['mean_mm']:.3f}"
    assert ">mcpc<" in fragment and ">ur10<" in fragment


def test_calibration_summary_equals_the_cli_reports(cli_calibration, tmp_path):
    """In memory (Python) and from calibrate's directory (idcal report): one summary."""
    directory = cli_calibration["dir"]
    from_files = idcal._idcal._report_summary_html(str(directory))
    in_memory = idcal._idcal._calibration_summary_html((directory / "metrics.json").read_text(),
                                                       (directory / "calibration.yaml").read_text())
    assert in_memory == from_files.replace(str(directory), "idcal.calibrate()")
    out = tmp_path / "r.html"
    r = run_cli("report", directory, "--out", out)
    assert r.returncode == 0, r.stderr
    assert from_files in out.read_text()


def test_run_result_repr_html_shows_the_run(tmp_path):
    result = idcal.run_experiment("configs/ur10_calibration.yaml", out=tmp_path / "run",
                                  overrides={"split.repeats": 2, "calibration.model": ["mcpc"],
                                             "outputs.figures": False})
    fragment = result._repr_html_()
    assert fragment.startswith('<div class="idcal-summary" data-kind="run">')
    assert ">ur10_calibration<" in fragment
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    found = spans(fragment)
    for key in ["nominal.test.mean_mm", "geometric.test.mean_mm", "protocol.splits"]:
        assert key in found, key
    for key, (value, text) in found.items():
        assert value == lookup(metrics, key), key
    assert found["protocol.splits"] == (2.0, "2")


def test_summary_of_a_directory_of_no_known_kind_is_an_input_error(tmp_path):
    with pytest.raises(idcal.InputError, match="expected an output directory of idcal calibrate") as e:
        idcal._idcal._report_summary_html(str(tmp_path))
    assert e.value.file == str(tmp_path)
