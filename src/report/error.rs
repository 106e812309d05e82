use plotters::drawing::DrawingAreaErrorKind;

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// An argument is outside what the figure can show.
    #[error("invalid {field} = {value}: expected {expected}")]
    InvalidInput { field: &'static str, value: String, expected: String },
    /// The drawing backend failed (it only draws into memory, so this means a bug or no memory).
    #[error("drawing failed: {0}")]
    Drawing(String),
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Encoding(String),
}

impl ReportError {
    pub(crate) fn invalid(field: &'static str, value: impl std::fmt::Display, expected: impl Into<String>) -> Self {
        ReportError::InvalidInput { field, value: value.to_string(), expected: expected.into() }
    }
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for ReportError {
    fn from(error: DrawingAreaErrorKind<E>) -> Self {
        ReportError::Drawing(error.to_string())
    }
}
