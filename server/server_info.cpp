// placeholder so mudcrack_server_lib has a source until the service lands (issue 6).
namespace mudcrack::server {}
