//! modelDescription.xml, the GUID and the HTML documentation, all generated from a model's table.

mod html;
pub mod units;
mod xml;

pub use html::{documentation_html, parameters_markdown};
pub use xml::{guid, model_description_xml};
