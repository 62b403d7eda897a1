"""Tests for python/mudcrack/settings.py: the CLI's order (argument, environment, config file,
default), its config file's format and its errors, TLS implied by a CA file, the token never shown."""
from __future__ import annotations

from pathlib import Path

import pytest

from mudcrack import ConfigError, resolve_settings


def write_config(root: Path, text: str) -> Path:
    path = root / "mudcrack" / "config"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_with_nothing_configured_the_default_server_and_no_token_are_used(tmp_path: Path) -> None:
    s = resolve_settings(env={"HOME": str(tmp_path)})
    assert (s.server, s.token, s.ca_cert, s.tls, s.config_path) == ("127.0.0.1:7878", "", "", False, "")


def test_arguments_win_over_the_environment_which_wins_over_the_config_file(tmp_path: Path) -> None:
    write_config(tmp_path, "server = file:1\ntoken = file-token\nca_cert = /file/ca.pem\n")
    env = {"XDG_CONFIG_HOME": str(tmp_path)}
    s = resolve_settings(env=env)
    assert (s.server, s.token, s.ca_cert, s.tls) == ("file:1", "file-token", "/file/ca.pem", True)
    env.update(MUDCRACK_SERVER="env:2", MUDCRACK_TOKEN="env-token", MUDCRACK_CA_CERT="")
    s = resolve_settings(env=env)
    assert (s.server, s.token, s.ca_cert) == ("env:2", "env-token", "/file/ca.pem")  # an empty variable is unset
    s = resolve_settings("arg:3", "arg-token", "", env=env)
    assert (s.server, s.token) == ("arg:3", "arg-token")


def test_the_config_file_is_read_from_home_when_xdg_config_home_is_unset(tmp_path: Path) -> None:
    path = write_config(tmp_path / ".config", "token = 'quoted'  # a comment\n\n[table]\ntls = yes\n")
    s = resolve_settings(env={"HOME": str(tmp_path)})
    assert (s.token, s.tls, s.config_path) == ("quoted", True, str(path))


def test_a_malformed_or_unknown_config_line_names_the_file_line_and_allowed_keys(tmp_path: Path) -> None:
    path = write_config(tmp_path, "server = a:1\njust words\n")
    with pytest.raises(ConfigError, match=rf"{path}:2: expected `key = value` \(keys: server, token, ca_cert, tls\)"):
        resolve_settings(env={"XDG_CONFIG_HOME": str(tmp_path)})
    write_config(tmp_path, "colour = blue\n")
    with pytest.raises(ConfigError, match=r':1: unknown key "colour"'):
        resolve_settings(env={"XDG_CONFIG_HOME": str(tmp_path)})


def test_the_token_is_never_shown_in_the_settings_repr(tmp_path: Path) -> None:
    s = resolve_settings(token="mct_secret", env={"HOME": str(tmp_path)})
    assert "mct_secret" not in repr(s) and "<set>" in repr(s)
