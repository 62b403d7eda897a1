"""The client's exceptions: one class per gRPC status the service returns (simulation_service.proto),
each carrying the server's message and, for INVALID_ARGUMENT, the field violations of its
google.rpc.BadRequest details (the case JSON path of each bad field and what is allowed)."""
from __future__ import annotations

from typing import Dict, List, Optional, Tuple, Type

import grpc


class MudcrackError(Exception):
    """A failed call to mudcrackd (or a client-side problem with one).

    Attributes: ``code`` (a grpc.StatusCode, or None for client-side errors), ``message`` (the
    server's text), ``violations`` (``(field_path, description)`` pairs from BadRequest details)."""

    def __init__(self, message: str, code: Optional[grpc.StatusCode] = None,
                 violations: Optional[List[Tuple[str, str]]] = None) -> None:
        self.code = code
        self.message = message
        self.violations: List[Tuple[str, str]] = list(violations or [])
        super().__init__(self._describe())

    def _describe(self) -> str:
        head = f"{self.code.name}: " if self.code is not None else ""
        listed = [f"{f}: {d}" if f else d for f, d in self.violations]
        missing = [v for v in listed if v not in self.message]  # the server's message usually lists them
        return head + self.message + (f" ({'; '.join(missing)})" if missing else "")


class InvalidArgumentError(MudcrackError, ValueError):
    """INVALID_ARGUMENT or OUT_OF_RANGE: a bad case, override or request (see ``violations``)."""


class NotFoundError(MudcrackError, LookupError):
    """NOT_FOUND: no such job or artefact — or another user's job, which is never revealed."""


class AuthenticationError(MudcrackError, PermissionError):
    """UNAUTHENTICATED: no token, or a token the server does not know."""


class PermissionDeniedError(MudcrackError, PermissionError):
    """PERMISSION_DENIED: the token is valid but the call is not allowed to its user."""


class QuotaExceededError(MudcrackError):
    """RESOURCE_EXHAUSTED: a per-user or server quota or limit was reached."""


class FailedPreconditionError(MudcrackError):
    """FAILED_PRECONDITION: not possible in the job's state (e.g. cancelling a finished job)."""


class UnavailableError(MudcrackError, ConnectionError):
    """UNAVAILABLE: mudcrackd is unreachable or shutting down."""


class DeadlineExceededError(MudcrackError, TimeoutError):
    """DEADLINE_EXCEEDED: the call took longer than its timeout."""


class ConfigError(MudcrackError, ValueError):
    """A malformed config file or connection setting (client side, no status code)."""


_BY_CODE: Dict[grpc.StatusCode, Type[MudcrackError]] = {
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgumentError,
    grpc.StatusCode.OUT_OF_RANGE: InvalidArgumentError,
    grpc.StatusCode.NOT_FOUND: NotFoundError,
    grpc.StatusCode.UNAUTHENTICATED: AuthenticationError,
    grpc.StatusCode.PERMISSION_DENIED: PermissionDeniedError,
    grpc.StatusCode.RESOURCE_EXHAUSTED: QuotaExceededError,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPreconditionError,
    grpc.StatusCode.UNAVAILABLE: UnavailableError,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceededError,
}


def _violations(error: grpc.RpcError) -> List[Tuple[str, str]]:
    """The BadRequest field violations in the call's grpc-status-details-bin trailer (none if absent)."""
    try:
        trailers = error.trailing_metadata() or ()
    except Exception:  # not a call error (e.g. a channel-level failure)
        return []
    blob = next((v for k, v in trailers if k == "grpc-status-details-bin"), None)
    if not blob:
        return []
    from google.rpc import error_details_pb2, status_pb2  # generated at build time

    status = status_pb2.Status()
    try:
        status.ParseFromString(blob)
    except Exception:
        return []
    out: List[Tuple[str, str]] = []
    for any_detail in status.details:
        bad = error_details_pb2.BadRequest()
        if any_detail.Unpack(bad):
            out.extend((v.field, v.description) for v in bad.field_violations)
    return out


def from_rpc_error(error: grpc.RpcError, what: str = "", server: str = "", had_token: bool = True) -> MudcrackError:
    """The exception for a failed call: its class by status code, the server's message, hints like the CLI's."""
    code = error.code() if hasattr(error, "code") else None
    message = (error.details() if hasattr(error, "details") else None) or str(error)
    if code == grpc.StatusCode.UNAVAILABLE and server:
        message += f" (is mudcrackd running at {server}?)"
    if code == grpc.StatusCode.UNAUTHENTICATED and not had_token:
        message += " (no token: pass token=, set MUDCRACK_TOKEN or `token = ...` in ~/.config/mudcrack/config)"
    if what:
        message = f"{what}: {message}"
    cls = _BY_CODE.get(code, MudcrackError) if code is not None else MudcrackError
    return cls(message, code, _violations(error))
