//! The report page: escaped text, relative image paths only, well-formed tables, determinism.

use celltopo::report::html::{Block, Figure, Page, Section, Table, render};

fn figure(path: &str) -> Figure {
    Figure { path: path.into(), alt: "alt <text>".into(), caption: "caption & more".into() }
}

fn page_with(figures: Vec<Figure>) -> Page {
    Page {
        title: "Report <script>alert('x')</script> & \"quotes\"".into(),
        intro: vec!["a < b".into()],
        sections: vec![Section {
            heading: "Phase diagram <i>".into(),
            blocks: vec![
                Block::Paragraph("J_BB > J_OO".into()),
                Block::Figures(figures),
                Block::Table(Table {
                    caption: "Table 1".into(),
                    header_groups: vec![],
                    header: vec!["feature".into(), "ours".into(), "paper".into()],
                    rows: vec![vec!["H0 <both>".into(), "0.95".into(), "0.93".into()]],
                }),
            ],
        }],
    }
}

/// The values of every `attribute="…"` in `html`.
fn attribute_values<'a>(html: &'a str, attribute: &str) -> Vec<&'a str> {
    let needle = format!("{attribute}=\"");
    html.match_indices(&needle)
        .map(|(start, _)| {
            let rest = &html[start + needle.len()..];
            &rest[..rest.find('"').expect("closing quote")]
        })
        .collect()
}

#[test]
fn text_is_escaped_everywhere() {
    let html = render(&page_with(vec![figure("figures/a.png")])).unwrap();
    assert!(!html.contains("<script>"), "raw script tag in {html}");
    assert!(html.contains("<title>Report &lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;quotes&quot;</title>"));
    assert!(html.contains("<h2>Phase diagram &lt;i&gt;</h2>"));
    assert!(html.contains("<p>J_BB &gt; J_OO</p>"));
    assert!(html.contains("alt=\"alt &lt;text&gt;\""));
    assert!(html.contains("<figcaption>caption &amp; more</figcaption>"));
    assert!(html.contains("<td>H0 &lt;both&gt;</td>"));
}

#[test]
fn every_image_and_link_is_relative_and_nothing_is_loaded_from_elsewhere() {
    let html = render(&page_with(vec![figure("figures/sheet J_BO=0.1.png"), figure("diagram.png")])).unwrap();
    let sources = attribute_values(&html, "src");
    assert_eq!(sources, ["figures/sheet%20J_BO%3D0.1.png", "diagram.png"]);
    for value in sources.iter().chain(&attribute_values(&html, "href")) {
        // In-page anchors and the empty inline favicon are the only non-file links.
        if value.starts_with('#') || *value == "data:," {
            continue;
        }
        assert!(!value.starts_with('/') && !value.contains(':') && !value.contains(".."), "{value:?} is not relative");
    }
    assert!(!html.contains("<script"), "the page needs no JavaScript");
    assert!(!html.contains("http"), "no external resources");
}

#[test]
fn absolute_or_escaping_paths_are_rejected() {
    for path in ["/tmp/a.png", "https://example.org/a.png", "../a.png", "file:///a.png"] {
        let error = render(&page_with(vec![figure(path)])).unwrap_err().to_string();
        assert!(error.contains("figure path"), "{path}: {error}");
    }
}

#[test]
fn table_rows_must_match_the_header() {
    let mut page = page_with(vec![]);
    page.sections[0].blocks.push(Block::Table(Table {
        caption: "bad".into(),
        header_groups: vec![],
        header: vec!["a".into(), "b".into()],
        rows: vec![vec!["only one".into()]],
    }));
    let error = render(&page).unwrap_err().to_string();
    assert!(error.contains("table row length") && error.contains("bad"), "{error}");
}

#[test]
fn sections_are_linked_from_the_table_of_contents_and_output_is_deterministic() {
    let page = page_with(vec![figure("a.png")]);
    let html = render(&page).unwrap();
    assert!(html.contains("<a href=\"#section-1\">Phase diagram &lt;i&gt;</a>"));
    assert!(html.contains("<section id=\"section-1\">"));
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_eq!(html, render(&page).unwrap());
}

#[test]
fn grouped_headers_span_their_columns() {
    let mut page = page_with(vec![]);
    let table = Table {
        caption: "S1".into(),
        header_groups: vec![("".into(), 1), ("B+O".into(), 2)],
        header: vec!["reduction".into(), "ours".into(), "paper".into()],
        rows: vec![vec!["AE".into(), "0.95".into(), "0.93".into()]],
    };
    page.sections[0].blocks = vec![Block::Table(table.clone())];
    let html = render(&page).unwrap();
    assert!(html.contains("<tr><th colspan=\"1\"></th><th colspan=\"2\">B+O</th></tr>"), "{html}");
    let mut bad = table;
    bad.header_groups = vec![("B+O".into(), 2)];
    page.sections[0].blocks = vec![Block::Table(bad)];
    assert!(render(&page).unwrap_err().to_string().contains("header_groups"));
}
