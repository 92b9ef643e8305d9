"""lakecover_common.outdir: an output folder is replaced whole, and only when it holds nothing
but the command's own outputs; what it refuses is refused before any work, nothing deleted."""

import os
import stat

import pytest

from lakecover_common import outdir
from lakecover_common.errors import LakecoverError

OWNED = {'plan.json', 'plan.png', 'plan_bag'}


def write(out, names=('plan.json', 'plan.png')):
    with outdir.written_whole(out, 'plan.json', 'a plan', OWNED) as scratch:
        for name in names:
            (scratch / name).write_text(name)


def test_an_earlier_output_is_replaced_whole(tmp_path):
    out = tmp_path / 'plan'
    write(out)
    write(out, ['plan.json'])
    assert [p.name for p in out.iterdir()] == ['plan.json']  # the earlier plot is gone with its folder
    assert [p.name for p in tmp_path.iterdir()] == ['plan']  # no scratch or old copy left beside it


def test_a_gis_sidecar_of_an_output_goes_with_the_folder(tmp_path):
    out = tmp_path / 'plan'
    write(out)
    (out / 'plan.png.aux.xml').write_text('<PAMDataset/>')  # QGIS opened the plot
    write(out)
    assert sorted(p.name for p in out.iterdir()) == ['plan.json', 'plan.png']
    (out / 'notes.aux.xml').write_text('<PAMDataset/>')  # beside no output of ours: someone else's
    with pytest.raises(LakecoverError, match=r'not a plan \(notes.aux.xml\)'):
        write(out)


def test_an_old_copy_left_by_a_killed_run_does_not_block_the_next(tmp_path):
    out = tmp_path / 'plan'
    write(out)
    left = tmp_path / f'.lakecover-old-{os.getpid()}'  # killed while it removed the earlier folder
    (left / 'plan_bag').mkdir(parents=True)
    write(out, ['plan.json'])
    assert [p.name for p in out.iterdir()] == ['plan.json']


def test_a_folder_with_a_file_it_does_not_own_is_refused_and_kept(tmp_path):
    out = tmp_path / 'plan'
    write(out)
    (out / 'notes.txt').write_text('mine')
    (out / 'photos').mkdir()
    with pytest.raises(LakecoverError, match=r'holds files that are not a plan \(notes.txt, photos\)'):
        write(out)
    assert sorted(p.name for p in out.iterdir()) == ['notes.txt', 'photos', 'plan.json', 'plan.png']
    other = tmp_path / 'other'  # owned names without the marker are somebody else's too
    other.mkdir()
    (other / 'plan.png').write_text('a photo')
    with pytest.raises(LakecoverError, match=r'holds files that are not a plan; give'):
        write(other)


def test_an_input_inside_the_folder_is_refused_even_before_it_exists(tmp_path):
    out = tmp_path / 'new'
    for inside in (out / 'state.json', out, out / 'sub' / 'lake.tif'):
        with pytest.raises(LakecoverError, match=r'replaces the folder whole: keep it elsewhere'):
            outdir.check_out_dir(out, 'plan.json', 'a plan', OWNED, [inside])
    assert outdir.check_out_dir(out, 'plan.json', 'a plan', OWNED, [tmp_path / 'new.tif']) == out
    assert not out.exists()


def test_the_current_folder_and_its_parents_are_refused(tmp_path, monkeypatch):
    here = tmp_path / 'plan'
    here.mkdir()
    monkeypatch.chdir(here)
    for given in ('.', '', '..', '/'):
        with pytest.raises(LakecoverError, match='is or holds the current folder'):
            outdir.check_out_dir(given, 'plan.json', 'a plan', OWNED)
    write('sub')  # a relative folder below it is fine
    assert (here / 'sub' / 'plan.json').is_file()


def test_a_symbolic_link_is_written_through_and_kept(tmp_path):
    target = tmp_path / 'day1'
    write(target)
    link = tmp_path / 'latest'
    link.symlink_to(target)
    write(link, ['plan.json'])
    assert link.is_symlink() and [p.name for p in target.iterdir()] == ['plan.json']
    assert sorted(p.name for p in tmp_path.iterdir()) == ['day1', 'latest']


def test_permission_bits_are_the_earlier_folders_or_the_umasks(tmp_path):
    old = os.umask(0o027)
    try:
        write(tmp_path / 'new')
        assert stat.S_IMODE((tmp_path / 'new').stat().st_mode) == 0o750  # as mkdir would make it
    finally:
        os.umask(old)
    (tmp_path / 'new').chmod(0o755)
    write(tmp_path / 'new')
    assert stat.S_IMODE((tmp_path / 'new').stat().st_mode) == 0o755


def test_a_long_folder_name_still_fits_its_scratch(tmp_path):
    out = tmp_path / ('p' * 250)  # the file system allows 255 bytes a name
    write(out)
    assert (out / 'plan.json').is_file()


def test_a_writer_that_writes_a_name_it_does_not_own_leaves_the_folder_as_it_was(tmp_path):
    out = tmp_path / 'plan'
    write(out)
    with pytest.raises(LakecoverError, match=r'wrote files it does not own: extra\.txt'):
        write(out, ['plan.json', 'extra.txt'])
    assert sorted(p.name for p in out.iterdir()) == ['plan.json', 'plan.png']
    assert [p.name for p in tmp_path.iterdir()] == ['plan']
