pub fn run(_a:&Args)->std::process::ExitCode{std::process::ExitCode::FAILURE}
#[derive(clap::Args)] pub struct Args{}
