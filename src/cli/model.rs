//! `--model FILE` of the window, `render` and `inspect`: the model replaces the object of the
//! preset or params the command starts from.

use std::path::Path;

use shadelab::Params;
use shadelab::model::{self, ModelError};
use shadelab::scene::Object;

/// Sets `FILE` as the object of `params`, loading it once here so a bad file is reported
/// (naming it and what is allowed) before any other work.
pub fn apply(params: &mut Params, file: Option<&Path>) -> Result<(), ModelError> {
    let Some(file) = file else { return Ok(()) };
    model::load(file)?;
    // Absolute, so the params embedded in an exported PNG find it from any folder.
    params.scene.object = Object::Model(std::path::absolute(file).unwrap_or_else(|_| file.to_owned()));
    Ok(())
}
