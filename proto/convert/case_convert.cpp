// placeholder so the library has a source; replaced by the Case <-> CaseSpec conversion.
namespace mudcrack {}
