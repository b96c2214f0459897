"""The PDF's table layout (derivations.book.sphinx_ext): every column at least its
longest word, the widths filling the text width, a smaller size only when
the words need it, number and unit kept together, tall tables allowed to
break across pages. The PDF build itself counts overfull boxes
(tools/build_pdf.sh); these tests pin the rules that keep it at none.
"""
import pytest
from docutils import nodes

from derivations.book import sphinx_ext as SX


def _entry(*parts):
    """A table cell of text runs; a ('literal', text) part is inline code."""
    para = nodes.paragraph()
    for part in parts:
        if isinstance(part, tuple):
            para += nodes.literal(part[1], part[1])
        else:
            para += nodes.Text(part)
    return nodes.entry("", para)


def test_cell_widths_longest_word_and_line():
    word, line = SX.cell_widths(_entry("ab abcdef a"), head=False)
    assert word == pytest.approx(6 * SX.CHAR_PT["body"])
    assert line == pytest.approx(11 * SX.CHAR_PT["body"])
    # a literal is wider per character, and a header wider than body text
    lit, _ = SX.cell_widths(_entry(("literal", "abcdef")), head=False)
    head, _ = SX.cell_widths(_entry("abcdef"), head=True)
    assert lit > word and head > word
    # a soft line break separates words; a no-break space joins them
    assert SX.cell_widths(_entry("ab\nabcdef"), head=False)[0] == pytest.approx(6 * SX.CHAR_PT["body"])
    assert SX.cell_widths(_entry("0.0035\u00a0°/h"), head=False)[0] == pytest.approx(10 * SX.CHAR_PT["body"])


def test_cell_widths_word_runs_across_text_nodes():
    # "ab" + literal "cd" without a blank between them is one word
    word, _ = SX.cell_widths(_entry("ab", ("literal", "cd")), head=False)
    assert word == pytest.approx(2 * SX.CHAR_PT["body"] + 2 * SX.CHAR_PT["literal"])


@pytest.mark.parametrize("minimum,natural", [
    ([30, 20, 60], [300, 40, 900]),
    ([10, 10, 10, 10], [20, 20, 20, 20]),      # no wrapping needed
    ([80, 70, 60, 50, 40], [400, 300, 200, 100, 50]),
])
def test_fit_columns_every_word_fits_and_the_width_is_filled(minimum, natural):
    widths, scale, command = SX.fit_columns(minimum, natural)
    assert sum(widths) == pytest.approx(SX.TEXT_WIDTH_PT)
    for w, m in zip(widths, minimum):
        assert w - SX.COLUMN_PAD_PT >= scale * m - 1e-9
    assert (scale, command) == (1.0, None)


def test_fit_columns_shrinks_only_when_the_words_need_it():
    room = SX.TEXT_WIDTH_PT - 4 * SX.COLUMN_PAD_PT
    words = [room / 4 * 1.05] * 4                  # 5 % too wide at 8 pt
    widths, scale, command = SX.fit_columns(words, [2 * w for w in words])
    assert scale < 1 and command == r"\scriptsize"
    assert all(w - SX.COLUMN_PAD_PT >= scale * m - 1e-9 for w, m in zip(widths, words))
    with pytest.raises(ValueError, match="longest words"):
        SX.fit_columns([room] * 4, [room] * 4)      # not even at 7 pt


def test_fit_columns_shares_by_what_a_column_needs_beyond_its_word():
    widths, _, _ = SX.fit_columns([20, 20], [1000, 200])
    assert widths[0] > widths[1]


def test_fits_one_line():
    room = SX.TEXT_WIDTH_PT - 2 * SX.COLUMN_PAD_PT
    assert SX.fits_one_line([room / 2, room / 2])
    assert not SX.fits_one_line([room / 2, room / 2 + 1])


def test_join_number_units_in_cells_not_in_literals():
    table = nodes.table()
    table += _entry("0.0035 °/h and 6.7 min, 137° right turn, 24 flights", ("literal", "3 m"))
    SX.join_number_units(table)
    text = [str(t) for t in table.findall(nodes.Text)]
    assert text[0] == "0.0035\u00a0°/h and 6.7\u00a0min, 137° right turn, 24\u00a0flights"
    assert text[1] == "3 m"


def test_table_height_grows_with_wrapped_lines():
    w = [100.0, 100.0]
    one_line = [[(10.0, 50.0), (10.0, 50.0)]] * 10
    three_lines = [[(10.0, 250.0), (10.0, 50.0)]] * 10
    assert SX.table_height(three_lines, w) == pytest.approx(
        SX.table_height(one_line, w) + 10 * 2 * SX.LINE_PT)


def test_join_symbols_boxes_a_symbol_not_an_identifier_nor_a_literal():
    table = nodes.table()
    table += _entry("gyro angle random walk N_ω and a_max, σ_a; delta_theta", ("literal", "a_max"))
    SX.join_symbols(table)
    raw = [str(r.astext()) for r in table.findall(nodes.raw)]
    assert raw == [r"\mbox{N\textunderscore{}ω}", r"\mbox{a\textunderscore{}max}",
                   r"\mbox{σ\textunderscore{}a}"]
    texts = [str(t) for t in table.findall(nodes.Text) if not isinstance(t.parent, nodes.raw)]
    assert "".join(texts) == "gyro angle random walk  and , ; delta_thetaa_max"
    SX.join_symbols(table)               # twice is once
    assert len(list(table.findall(nodes.raw))) == 3
