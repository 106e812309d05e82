//! The report page: one static HTML file with inline CSS, no scripts, no external resources,
//! and only relative links, so it works from a copied folder or an unpacked archive.

use std::fmt::Write;

use super::error::ReportError;

/// The whole page.
#[derive(Clone, Debug, Default)]
pub struct Page {
    /// Page title, also the top heading.
    pub title: String,
    /// Paragraphs under the title (what was run, where the data are).
    pub intro: Vec<String>,
    /// Sections, listed in a table of contents at the top.
    pub sections: Vec<Section>,
}

/// One section: a heading and its content, in order.
#[derive(Clone, Debug, Default)]
pub struct Section {
    pub heading: String,
    pub blocks: Vec<Block>,
}

/// A piece of section content.
#[derive(Clone, Debug)]
pub enum Block {
    /// A paragraph of plain text (escaped; no markup).
    Paragraph(String),
    /// Figures laid out side by side, wrapping on narrow screens.
    Figures(Vec<Figure>),
    /// A table.
    Table(Table),
}

/// An image file beside the page.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Path relative to the page's folder, with `/` separators (e.g. "figures/sheet_jbo_0.1.png").
    pub path: String,
    /// Text alternative for screen readers and broken images.
    pub alt: String,
    /// Caption under the image (may be empty).
    pub caption: String,
}

/// A table of text cells; every row must have as many cells as the header.
#[derive(Clone, Debug, Default)]
pub struct Table {
    pub caption: String,
    /// Optional row above the header whose cells span several columns, as the paper's tables
    /// group columns (e.g. ("B", 3), ("O", 3), ("B+O", 3)); spans must add up to the header's
    /// length. Empty for none.
    pub header_groups: Vec<(String, usize)>,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:0 auto;max-width:1400px;padding:0 1.5em 3em;color:#222;line-height:1.45}\
h1{margin-top:1em}h2{margin-top:2em;border-bottom:1px solid #ccc;padding-bottom:.2em}\
nav ol{columns:2;max-width:60em}\
.figures{display:flex;flex-wrap:wrap;gap:1.2em;align-items:flex-start}\
figure{margin:0;max-width:100%}figure img{max-width:100%;height:auto;border:1px solid #ddd}\
figcaption{font-size:.9em;color:#555;max-width:40em}\
table{border-collapse:collapse;margin:1em 0;font-size:.92em}caption{text-align:left;font-weight:600;padding:.3em 0}\
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right}th{background:#f3f3f3}th[colspan]{text-align:center}\
td:first-child,th:first-child{text-align:left}";

/// The line in every page's head that marks a folder as a celltopo report, so writing a report
/// replaces an earlier one but never an unrelated folder.
pub const GENERATOR: &str = "<meta name=\"generator\" content=\"celltopo\">";

/// Renders `page` as a complete HTML5 document. All text is escaped; image paths are checked
/// to be relative and inside the page's folder (no scheme, no leading `/` or `\`, no `..`) and
/// are percent-encoded. The output depends on `page` only (no dates), so it can be diffed.
pub fn render(page: &Page) -> Result<String, ReportError> {
    let mut html = String::new();
    html.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    html.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    html.push_str(GENERATOR);
    html.push('\n');
    // An empty inline icon stops browsers from requesting /favicon.ico (a console error offline).
    html.push_str("<link rel=\"icon\" href=\"data:,\">\n");
    writeln!(html, "<title>{}</title>", escape(&page.title)).ok();
    writeln!(html, "<style>{STYLE}</style>\n</head>\n<body>").ok();
    writeln!(html, "<h1>{}</h1>", escape(&page.title)).ok();
    for paragraph in &page.intro {
        writeln!(html, "<p>{}</p>", escape(paragraph)).ok();
    }
    if !page.sections.is_empty() {
        html.push_str("<nav>\n<ol>\n");
        for (index, section) in page.sections.iter().enumerate() {
            writeln!(html, "<li><a href=\"#section-{}\">{}</a></li>", index + 1, escape(&section.heading)).ok();
        }
        html.push_str("</ol>\n</nav>\n");
    }
    for (index, section) in page.sections.iter().enumerate() {
        writeln!(html, "<section id=\"section-{}\">\n<h2>{}</h2>", index + 1, escape(&section.heading)).ok();
        for block in &section.blocks {
            render_block(&mut html, block)?;
        }
        html.push_str("</section>\n");
    }
    html.push_str("</body>\n</html>\n");
    Ok(html)
}

fn render_block(html: &mut String, block: &Block) -> Result<(), ReportError> {
    match block {
        Block::Paragraph(text) => {
            writeln!(html, "<p>{}</p>", escape(text)).ok();
        }
        Block::Figures(figures) => {
            html.push_str("<div class=\"figures\">\n");
            for figure in figures {
                let href = relative_href(&figure.path)?;
                // The image links to itself so a click opens it at full size.
                writeln!(html, "<figure><a href=\"{href}\"><img src=\"{href}\" alt=\"{}\"></a>", escape(&figure.alt)).ok();
                if !figure.caption.is_empty() {
                    writeln!(html, "<figcaption>{}</figcaption>", escape(&figure.caption)).ok();
                }
                html.push_str("</figure>\n");
            }
            html.push_str("</div>\n");
        }
        Block::Table(table) => render_table(html, table)?,
    }
    Ok(())
}

fn render_table(html: &mut String, table: &Table) -> Result<(), ReportError> {
    if let Some(r) = table.rows.iter().position(|row| row.len() != table.header.len()) {
        return Err(ReportError::invalid(
            "table row length",
            format!("{} at row {r} of table {:?}", table.rows[r].len(), table.caption),
            format!("{} (the header's length)", table.header.len()),
        ));
    }
    let spanned: usize = table.header_groups.iter().map(|(_, span)| span).sum();
    if !table.header_groups.is_empty() && (spanned != table.header.len() || table.header_groups.iter().any(|(_, span)| *span == 0)) {
        return Err(ReportError::invalid(
            "table header_groups spans",
            format!("{:?} in table {:?}", table.header_groups.iter().map(|(_, span)| span).collect::<Vec<_>>(), table.caption),
            format!("spans ≥ 1 adding up to {} (the header's length)", table.header.len()),
        ));
    }
    html.push_str("<table>\n");
    if !table.caption.is_empty() {
        writeln!(html, "<caption>{}</caption>", escape(&table.caption)).ok();
    }
    html.push_str("<thead>");
    if !table.header_groups.is_empty() {
        html.push_str("<tr>");
        for (name, span) in &table.header_groups {
            write!(html, "<th colspan=\"{span}\">{}</th>", escape(name)).ok();
        }
        html.push_str("</tr>\n");
    }
    html.push_str("<tr>");
    for cell in &table.header {
        write!(html, "<th>{}</th>", escape(cell)).ok();
    }
    html.push_str("</tr></thead>\n<tbody>\n");
    for row in &table.rows {
        html.push_str("<tr>");
        for cell in row {
            write!(html, "<td>{}</td>", escape(cell)).ok();
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</tbody>\n</table>\n");
    Ok(())
}

/// Escapes text for use in element content and double- or single-quoted attributes.
pub fn escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&#39;"),
            _ => escaped.push(c),
        }
    }
    escaped
}

/// Checks that `path` stays inside the page's folder and percent-encodes every byte outside
/// the URL-safe set (letters, digits, `-._~/`), so names with spaces, `#`, `?` or `%` still
/// resolve to the file.
fn relative_href(path: &str) -> Result<String, ReportError> {
    let reject = |why: &str| Err(ReportError::invalid("figure path", format!("{path:?}"), why));
    if path.is_empty() {
        return reject("a non-empty relative path");
    }
    if path.starts_with('/') || path.starts_with('\\') {
        return reject("a relative path (no leading / or \\)");
    }
    if path.contains(':') {
        // Rules out schemes (http:, file:, data:) and Windows drive letters alike.
        return reject("a relative path without ':' (no URL scheme or drive letter)");
    }
    if path.split(['/', '\\']).any(|part| part == "..") {
        return reject("a path inside the report folder (no '..')");
    }
    let mut href = String::with_capacity(path.len());
    for byte in path.bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~/".contains(&byte) {
            href.push(char::from(byte));
        } else {
            write!(href, "%{byte:02X}").ok();
        }
    }
    Ok(href)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hrefs_are_percent_encoded() {
        assert_eq!(relative_href("figures/J_BO 0.1#a.png").unwrap(), "figures/J_BO%200.1%23a.png");
        assert_eq!(relative_href("é.png").unwrap(), "%C3%A9.png");
    }

    #[test]
    fn paths_leaving_the_folder_are_rejected() {
        for path in ["", "/abs.png", "\\abs.png", "http://x/y.png", "data:image/png;base64,AA", "C:/x.png", "../up.png", "a/../../b.png"] {
            assert!(relative_href(path).is_err(), "{path:?} was accepted");
        }
    }
}
