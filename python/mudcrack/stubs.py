"""The generated gRPC stubs of mudcrack.v1, imported once with an error that says how to build them."""
try:
    from mudcrack.v1 import calibration_pb2, case_pb2, job_pb2, results_pb2, study_pb2  # noqa: F401
    from mudcrack.v1 import simulation_service_pb2 as service_pb2
    from mudcrack.v1 import simulation_service_pb2_grpc as service_grpc
except ImportError as e:  # pragma: no cover - a setup problem, not a code path
    raise ImportError(
        "mudcrack's gRPC stubs are not built or not on the path: run `cmake --build build --target "
        "mudcrack_python` and put both python/ and build/python on PYTHONPATH "
        f"(needs Debian's python3-grpcio and python3-protobuf): {e}") from e

__all__ = ["calibration_pb2", "case_pb2", "job_pb2", "results_pb2", "service_pb2", "service_grpc", "study_pb2"]
