//! Typst markup to PDF, in-process: a minimal Typst `World` whose only files are the main
//! markup and the in-memory figures it imports, and whose only fonts are the ones compiled
//! into the binary (Typst's own bundle: Libertinus Serif, New Computer Modern and its math
//! face, DejaVu Sans Mono; plus the DejaVu Sans of the figures). No file system, no system
//! fonts, no clock: the same markup gives the same PDF bytes.

use std::collections::HashMap;
use std::sync::OnceLock;
use typst::diag::{FileError, FileResult, Severity, SourceDiagnostic};
use typst::foundations::Duration;
use typst::foundations::{Bytes, Datetime, Smart};
use typst::syntax::{FileId, RootedPath, Source, VirtualPath, VirtualRoot};
use typst::text::{Font, FontBook};
use typst::utils::LazyHash;
use typst::{Library, LibraryExt, World, WorldExt};
use typst_layout::PagedDocument;

/// Why a document did not typeset.
#[derive(Debug, thiserror::Error)]
pub enum TypesetError {
    #[error("typesetting failed: {0}")]
    Markup(String),
    #[error("PDF export failed: {0}")]
    Export(String),
    #[error("bad file name `{0}` for the typesetter")]
    Path(String),
}

/// The fonts every document may use, parsed once.
struct Fonts {
    book: LazyHash<FontBook>,
    fonts: Vec<Font>,
}

fn fonts() -> &'static Fonts {
    static FONTS: OnceLock<Fonts> = OnceLock::new();
    FONTS.get_or_init(|| {
        let mut fonts: Vec<Font> = typst_assets::fonts()
            .flat_map(|data| Font::iter(Bytes::new(data)))
            .collect();
        fonts.extend(Font::iter(Bytes::new(super::figures::DEJAVU)));
        Fonts {
            book: LazyHash::new(FontBook::from_fonts(&fonts)),
            fonts,
        }
    })
}

fn library() -> &'static LazyHash<Library> {
    static LIBRARY: OnceLock<LazyHash<Library>> = OnceLock::new();
    LIBRARY.get_or_init(|| LazyHash::new(Library::default()))
}

fn file_id(path: &str) -> Result<FileId, TypesetError> {
    let vpath = VirtualPath::new(path).map_err(|_| TypesetError::Path(path.to_string()))?;
    Ok(RootedPath::new(VirtualRoot::Project, vpath).intern())
}

/// The main markup and the files it may read, all in memory.
struct Memory {
    main: Source,
    files: HashMap<FileId, Bytes>,
}

impl World for Memory {
    fn library(&self) -> &LazyHash<Library> {
        library()
    }
    fn book(&self) -> &LazyHash<FontBook> {
        &fonts().book
    }
    fn main(&self) -> FileId {
        self.main.id()
    }
    fn source(&self, id: FileId) -> FileResult<Source> {
        if id == self.main.id() {
            Ok(self.main.clone())
        } else {
            Err(FileError::NotSource)
        }
    }
    fn file(&self, id: FileId) -> FileResult<Bytes> {
        self.files
            .get(&id)
            .cloned()
            .ok_or_else(|| FileError::NotFound(id.vpath().get_without_slash().into()))
    }
    fn font(&self, index: usize) -> Option<Font> {
        fonts().fonts.get(index).cloned()
    }
    fn today(&self, _offset: Option<Duration>) -> Option<Datetime> {
        // No clock: reports are reproducible byte for byte.
        None
    }
}

fn describe(diags: &[SourceDiagnostic], world: &Memory) -> String {
    let main = &world.main;
    diags
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .map(|d| {
            let at = world
                .range(d.span)
                .map(|r| {
                    let line = main.text()[..r.start].matches('\n').count() + 1;
                    format!(" (line {line} of the generated markup)")
                })
                .unwrap_or_default();
            let hints: String = d.hints.iter().map(|h| format!("; hint: {}", h.v)).collect();
            format!("{}{at}{hints}", d.message)
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Typeset `markup` (Typst) into PDF bytes. `files` are (path, bytes) pairs the markup may
/// read, e.g. `image("figures/fig.svg")`. `ident` names the document stably, so the PDF's
/// identifier does not change between runs.
pub fn typeset(
    markup: &str,
    files: &[(&str, &[u8])],
    ident: &str,
) -> Result<Vec<u8>, TypesetError> {
    let main = Source::new(file_id("/main.typ")?, markup.to_string());
    let mut map = HashMap::new();
    for (path, bytes) in files {
        map.insert(file_id(&format!("/{path}"))?, Bytes::new(bytes.to_vec()));
    }
    let world = Memory { main, files: map };
    let doc: PagedDocument = typst::compile(&world)
        .output
        .map_err(|d| TypesetError::Markup(describe(&d, &world)))?;
    let options = typst_pdf::PdfOptions {
        ident: Smart::Custom(ident.to_string()),
        creator: Smart::Custom(Some(format!("scalecert {}", env!("CARGO_PKG_VERSION")))),
        timestamp: None,
        ..Default::default()
    };
    typst_pdf::pdf(&doc, &options).map_err(|d| TypesetError::Export(describe(&d, &world)))
}

/// A single figure as a PDF page of exactly its size: the SVG placed by Typst, so its text
/// stays text in the figure's embedded font.
pub fn figure_pdf(svg: &str, size_pt: (u32, u32), ident: &str) -> Result<Vec<u8>, TypesetError> {
    let markup = format!(
        "#set document(title: \"{ident}\")\n\
         #set page(width: {}pt, height: {}pt, margin: 0pt)\n\
         #image(\"figure.svg\", width: 100%, height: 100%)\n",
        size_pt.0, size_pt.1
    );
    typeset(&markup, &[("figure.svg", svg.as_bytes())], ident)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typesets_text_and_math_deterministically_with_embedded_fonts() {
        let markup = "= Title\nThe margin is $overline(sigma) - underline(sigma) = 0.25$.\n#image(\"f.svg\", width: 2cm)\n";
        let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20"><rect width="40" height="20" fill="red"/><text x="2" y="15" font-family="DejaVu Sans" font-size="10">Ab</text></svg>"#;
        let a = typeset(markup, &[("f.svg", svg)], "test").expect("typesets");
        let b = typeset(markup, &[("f.svg", svg)], "test").expect("typesets");
        assert!(a == b, "same markup, same bytes");
        let doc = lopdf::Document::load_mem(&a).expect("parses");
        assert_eq!(doc.get_pages().len(), 1);
        let descriptors = doc
            .objects
            .values()
            .filter_map(|o| o.as_dict().ok())
            .filter(|d| {
                d.get(b"Type").and_then(|t| t.as_name()).ok() == Some(b"FontDescriptor".as_slice())
            })
            .collect::<Vec<_>>();
        assert!(
            descriptors.len() >= 3,
            "text, math and the figure's DejaVu Sans"
        );
        for d in descriptors {
            assert!(d.has(b"FontFile2") || d.has(b"FontFile3") || d.has(b"FontFile"));
        }
    }

    #[test]
    fn markup_errors_name_the_line() {
        let err = typeset("ok\n#nosuchfunction()\n", &[], "t").expect_err("unknown function");
        let msg = err.to_string();
        assert!(
            msg.contains("unknown variable") && msg.contains("line 2"),
            "{msg}"
        );
    }

    #[test]
    fn missing_files_are_reported() {
        let err = typeset("#image(\"gone.svg\")", &[], "t").expect_err("missing file");
        assert!(err.to_string().contains("gone.svg"), "{err}");
    }
}
