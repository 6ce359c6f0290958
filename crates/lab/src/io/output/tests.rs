//! Result files: only regular files or new paths are replaced; symlinks are followed.

use super::*;

fn temp(name: &str) -> forage_core::scratch::Scratch {
    forage_core::scratch::Scratch::new(&format!("output-{name}"))
}

#[test]
fn a_new_path_and_a_regular_file_are_written_whole() {
    let d = temp("regular");
    let p = d.join("a.csv");
    write_atomic(&p, b"one\n").expect("new");
    write_atomic(&p, b"two\n").expect("replace");
    assert_eq!(std::fs::read(&p).expect("read"), b"two\n");
    let left: Vec<_> = std::fs::read_dir(&d).expect("dir").flatten().collect();
    assert_eq!(left.len(), 1, "no temporary file left");
}

#[cfg(unix)]
#[test]
fn devices_pipes_folders_and_dangling_links_are_refused_and_left_alone() {
    let d = temp("special");
    for (p, kind) in [
        (PathBuf::from("/dev/null"), "is a device"),
        (d.to_path_buf(), "is a folder"),
    ] {
        let e = write_atomic(&p, b"x").expect_err("refused").to_string();
        assert!(e.contains(kind), "{e}");
    }
    {
        use std::os::unix::fs::FileTypeExt as _;
        let null = std::fs::metadata("/dev/null").expect("/dev/null");
        assert!(null.file_type().is_char_device(), "/dev/null left a device");
    }
    let fifo = d.join("pipe");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let e = write_atomic(&fifo, b"x").expect_err("pipe").to_string();
        assert!(e.contains("a named pipe"), "{e}");
    }
    let dangling = d.join("dangling");
    std::os::unix::fs::symlink(d.join("no/folder/t.csv"), &dangling).expect("symlink");
    let e = write_atomic(&dangling, b"x")
        .expect_err("dangling")
        .to_string();
    assert!(e.contains("does not exist"), "{e}");
    let to_dev = d.join("to-dev");
    std::os::unix::fs::symlink("/dev/null", &to_dev).expect("symlink");
    let e = write_atomic(&to_dev, b"x")
        .expect_err("a link to a device")
        .to_string();
    assert!(e.contains("is a device"), "{e}");
    let e = write_atomic(&d.join("no/such/folder.csv"), b"x")
        .expect_err("no folder")
        .to_string();
    assert!(e.contains("does not exist"), "{e}");
}

#[cfg(unix)]
#[test]
fn a_symlink_is_followed_and_survives() {
    let d = temp("link");
    let sub = d.join("real");
    std::fs::create_dir_all(&sub).expect("sub");
    let target = sub.join("t.csv");
    std::fs::write(&target, b"old").expect("target");
    let link = d.join("link.csv");
    std::os::unix::fs::symlink(&target, &link).expect("symlink");
    write_atomic(&link, b"new").expect("through the link");
    assert!(
        std::fs::symlink_metadata(&link)
            .expect("link")
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read(&target).expect("target"), b"new");
    // A relative link to a file not made yet: the file is made where the link points.
    let ahead = d.join("ahead.csv");
    std::os::unix::fs::symlink("real/later.csv", &ahead).expect("symlink");
    write_atomic(&ahead, b"later").expect("a link to a new file");
    assert_eq!(
        std::fs::read(sub.join("later.csv")).expect("made"),
        b"later"
    );
}

#[test]
fn one_file_for_two_outputs_is_refused() {
    let d = temp("twice");
    let a = d.join("x.csv");
    let e = distinct_outputs(&[("--timeseries", &a), ("--mcap", &d.join("./x.csv"))])
        .expect_err("same file")
        .to_string();
    assert!(e.contains("given for both --timeseries and --mcap"), "{e}");
    distinct_outputs(&[("--timeseries", &a), ("--mcap", &d.join("y.mcap"))]).expect("distinct");
}
