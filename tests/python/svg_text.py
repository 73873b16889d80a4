"""The text of a figure's SVG, as the figure tests read it back (matplotlib keeps text as
text with svg.fonttype = none)."""
import xml.etree.ElementTree as ET


def texts(svg):
    """The text of every <text> element of an SVG, in document order."""
    out = []
    for el in ET.parse(svg).iter():
        if el.tag.endswith("text"):
            out.append("".join(el.itertext()).strip())
    return [t for t in out if t]
