
mod kernel;
