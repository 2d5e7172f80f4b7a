//! Third-party licence texts per platform: generated from the Cargo metadata by cargo-about, one file
//! when every platform links the same crates, one per platform where they differ (aarch64-linux links
//! libc through cpufeatures, the x86_64 builds do not). Needs cargo-about.

use fmu_build::licenses::entries;
use fmu_build::platform::ALL;
use fmu_build::registry::find;
use fmu_build::{target_dir, workspace_root};

#[test]
fn every_platform_gets_the_texts_of_the_crates_it_links() {
    let root = workspace_root();
    let spec = find("ImsPlant").unwrap();
    let files = entries(&root, &target_dir(&root), spec, ALL).unwrap();
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "documentation/licenses/third-party-linux64.txt",
            "documentation/licenses/third-party-win64.txt",
            "documentation/licenses/third-party-aarch64-linux.txt"
        ]
    );
    let text = |i: usize| String::from_utf8(files[i].1.clone()).unwrap();
    assert!(!text(0).contains("libc 0."), "linux64 does not link libc");
    assert!(text(2).contains("libc 0."), "aarch64-linux does");
    for i in 0..3 {
        assert!(text(i).contains("postcard ") && text(i).contains("Permission is hereby granted"));
    }
    // The host build alone: one file.
    let host = entries(
        &root,
        &target_dir(&root),
        spec,
        std::slice::from_ref(&fmu_build::platform::HOST),
    )
    .unwrap();
    assert_eq!(host.len(), 1);
    assert_eq!(host[0].0, "documentation/licenses/third-party.txt");
    assert_eq!(
        host[0].1, files[0].1,
        "the host build links what the glibc-floor linux64 build links"
    );
}
