//! `--shader-dir DIR`: the shader set every command compiles.

use std::path::Path;

use anyhow::{Result, bail};
use shadelab::gpu::ShaderSet;

/// The built-in shaders, or DIR's files over them. A DIR that is not a folder is an error
/// (a typo would otherwise silently render the built-in shaders).
pub fn load(dir: Option<&Path>) -> Result<ShaderSet> {
    let Some(dir) = dir else { return Ok(ShaderSet::builtin()) };
    if !dir.is_dir() {
        bail!("--shader-dir {} is not a folder", dir.display());
    }
    Ok(ShaderSet::from_dir(dir)?)
}
