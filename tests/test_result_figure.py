"""Figure.from_matplotlib: SVG text that does not depend on what was drawn before."""


def _labelled_svg():
    from robocheck.analyses.core.result import Figure, pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(2.0, 1.5))
    ax.plot([0, 1], [0, 1])
    ax.set_xlabel(r"residual $\|r\|$ [N m]")
    ax.set_ylabel(r"$\tau_c$ (dashed)")
    return Figure.from_matplotlib(fig, "f", "", "").svg


def test_mathtext_is_parsed_once_per_process_and_the_svg_is_unchanged(monkeypatch):
    """matplotlib keys its mathtext cache on the parser object, and every SVG render makes
    a new one; robocheck's cache is keyed on the parse's arguments, so a second figure
    with the same labels parses nothing, and its SVG is the same text."""
    import matplotlib._mathtext as mathtext

    first = _labelled_svg()
    parses = []
    original = mathtext.Parser.parse

    def counting(self, s, *args, **kwargs):
        parses.append(s)
        return original(self, s, *args, **kwargs)

    monkeypatch.setattr(mathtext.Parser, "parse", counting)
    second = _labelled_svg()
    assert parses == []
    assert second == first
    assert first.count("<path") > 10  # the labels' glyphs are drawn as paths
