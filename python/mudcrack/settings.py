"""Where the client's server, token and CA certificate come from, by the CLI's rules
(client_cli/remote_client.cpp): arguments (non-empty ones) win over the environment
(MUDCRACK_SERVER, MUDCRACK_TOKEN, MUDCRACK_CA_CERT), which wins over the config file
($XDG_CONFIG_HOME/mudcrack/config, else ~/.config/mudcrack/config: lines ``key = value`` with keys
server, token, ca_cert, tls; ``#`` starts a comment; a missing file is fine)."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Optional

from mudcrack.errors import ConfigError

DEFAULT_SERVER = "127.0.0.1:7878"
_KEYS = "keys: server, token, ca_cert, tls"


@dataclass
class Settings:
    """A resolved connection: HOST:PORT, bearer token, CA file and whether to use TLS."""

    server: str = DEFAULT_SERVER
    token: str = ""
    ca_cert: str = ""         # PEM file of the CA that signed the server's certificate
    tls: bool = False         # TLS with the system's roots (implied by ca_cert)
    config_path: str = ""     # the config file that was read ("" when none)

    def __repr__(self) -> str:  # never print the token
        shown = "<set>" if self.token else "''"
        return (f"Settings(server={self.server!r}, token={shown}, ca_cert={self.ca_cert!r}, "
                f"tls={self.tls}, config_path={self.config_path!r})")


def config_path(env: Mapping[str, str]) -> Optional[Path]:
    """The config file the CLI reads: $XDG_CONFIG_HOME/mudcrack/config, else $HOME/.config/mudcrack/config."""
    if env.get("XDG_CONFIG_HOME"):
        return Path(env["XDG_CONFIG_HOME"]) / "mudcrack" / "config"
    if env.get("HOME"):
        return Path(env["HOME"]) / ".config" / "mudcrack" / "config"
    return None


def read_config(path: Path, settings: Settings) -> None:
    """Reads ``key = value`` lines of `path` into `settings`; a missing file is fine.

    Raises ConfigError naming the file and line of a malformed line or an unknown key."""
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except (FileNotFoundError, IsADirectoryError, PermissionError):
        return
    settings.config_path = str(path)
    for n, line in enumerate(text.splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if not line or line.startswith("["):  # blank, comment or a TOML table header
            continue
        if "=" not in line:
            raise ConfigError(f"{path}:{n}: expected `key = value` ({_KEYS})")
        key, value = (part.strip() for part in line.split("=", 1))
        if len(value) >= 2 and value[0] in "\"'" and value[-1] == value[0]:
            value = value[1:-1]
        if key == "server":
            settings.server = value
        elif key == "token":
            settings.token = value
        elif key == "ca_cert":
            settings.ca_cert = value
        elif key == "tls":
            settings.tls = value in ("true", "1", "yes")
        else:
            raise ConfigError(f'{path}:{n}: unknown key "{key}" ({_KEYS})')


def resolve_settings(server: Optional[str] = None, token: Optional[str] = None,
                     ca_cert: Optional[str] = None,
                     env: Optional[Mapping[str, str]] = None) -> Settings:
    """The settings the CLI would use with these flags: arguments, then the environment, then the config file.

    `env` defaults to os.environ (tests pass their own)."""
    env = os.environ if env is None else env
    s = Settings()
    path = config_path(env)
    if path is not None:
        read_config(path, s)
    for key, var in (("server", "MUDCRACK_SERVER"), ("token", "MUDCRACK_TOKEN"), ("ca_cert", "MUDCRACK_CA_CERT")):
        if env.get(var):
            setattr(s, key, env[var])
    for key, value in (("server", server), ("token", token), ("ca_cert", ca_cert)):
        if value:
            setattr(s, key, str(value))
    if s.ca_cert:
        s.tls = True
    return s
