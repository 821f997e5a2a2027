"""A small Markdown to HTML conversion for the report (no dependency).

It knows exactly what :mod:`sinktilt.plots.report` writes: ATX headings, paragraphs,
``-`` bullet lists, pipe tables, images on a line of their own, fenced code
blocks, and inline code, bold, italics and links.  Output is deterministic.
"""

import html
import re

_IMAGE = re.compile(r"^!\[([^\]]*)\]\(([^)\s]+)\)$")
_LINK = re.compile(r"\[([^\]]+)\]\(([^)\s]+)\)")
_CODE = re.compile(r"`([^`]+)`")
_BOLD = re.compile(r"\*\*([^*]+)\*\*")
_ITALIC = re.compile(r"(?<![*\w])\*([^*\s][^*]*)\*(?![*\w])")

_STYLE = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.4;color:#222}
table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}
th,td{border:1px solid #bbb;padding:0.25em 0.55em;text-align:left;vertical-align:top}
th{background:#eee}
img{max-width:100%;border:1px solid #ddd;margin:0.4em 0}
code{background:#f4f4f4;padding:0 0.2em}
pre{background:#f4f4f4;padding:0.6em;overflow-x:auto}"""


def inline(text):
    """Convert inline Markdown (code, bold, italics, links) of one line to HTML."""
    parts = []
    pos = 0
    # code spans first, so that their content is escaped but not formatted
    for match in _CODE.finditer(text):
        parts.append(_format(text[pos:match.start()]))
        parts.append("<code>%s</code>" % html.escape(match.group(1), quote=False))
        pos = match.end()
    parts.append(_format(text[pos:]))
    return "".join(parts)


def _format(text):
    text = html.escape(text, quote=False)
    text = _LINK.sub(lambda m: '<a href="%s">%s</a>' % (html.escape(m.group(2)), m.group(1)), text)
    text = _BOLD.sub(r"<strong>\1</strong>", text)
    return _ITALIC.sub(r"<em>\1</em>", text)


def _cells(line):
    line = line.strip()
    if line.startswith("|"):
        line = line[1:]
    if line.endswith("|") and not line.endswith("\\|"):
        line = line[:-1]
    # "\|" is a pipe inside a cell (the report escapes them so)
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line)]


def _is_rule(line):
    return bool(re.match(r"^\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?$", line.strip()))


def to_html(markdown, title="report"):
    """Convert the report's Markdown to a standalone HTML page.

    Parameters
    ----------
    markdown : str
    title : str
        The page title.

    Returns
    -------
    str
    """
    lines = markdown.split("\n")
    out = []
    para = []
    i = 0

    def flush():
        if para:
            out.append("<p>%s</p>" % " ".join(inline(p) for p in para))
            del para[:]

    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if stripped.startswith("```"):
            flush()
            code = []
            i += 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                code.append(lines[i])
                i += 1
            out.append("<pre><code>%s</code></pre>" % html.escape("\n".join(code), quote=False))
            i += 1
            continue
        heading = re.match(r"^(#{1,6})\s+(.*)$", stripped)
        if heading:
            flush()
            level = len(heading.group(1))
            out.append("<h%d>%s</h%d>" % (level, inline(heading.group(2)), level))
            i += 1
            continue
        image = _IMAGE.match(stripped)
        if image:
            flush()
            out.append('<p><img src="%s" alt="%s"></p>' % (html.escape(image.group(2)),
                                                           html.escape(image.group(1))))
            i += 1
            continue
        if stripped.startswith("|") and i + 1 < len(lines) and _is_rule(lines[i + 1]):
            flush()
            rows = ["<table>", "<tr>%s</tr>" % "".join("<th>%s</th>" % inline(c) for c in _cells(stripped))]
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append("<tr>%s</tr>" % "".join("<td>%s</td>" % inline(c) for c in _cells(lines[i])))
                i += 1
            rows.append("</table>")
            out.append("\n".join(rows))
            continue
        if re.match(r"^[-*]\s+", stripped):
            flush()
            items = []
            while i < len(lines) and re.match(r"^[-*]\s+", lines[i].strip()):
                items.append("<li>%s</li>" % inline(re.sub(r"^[-*]\s+", "", lines[i].strip())))
                i += 1
            out.append("<ul>\n%s\n</ul>" % "\n".join(items))
            continue
        if not stripped:
            flush()
        else:
            para.append(stripped)
        i += 1
    flush()
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>%s</title>\n"
            "<style>\n%s\n</style>\n</head>\n<body>\n%s\n</body>\n</html>\n"
            % (html.escape(title), _STYLE, "\n".join(out)))
