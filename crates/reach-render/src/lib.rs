//! Headless renderer for `reach` plans (see issue: renderer). Placeholder crate until then.
#![deny(missing_docs)]
